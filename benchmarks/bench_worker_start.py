"""What a study's worker process pays before its first run, in fresh interpreters.

Each case is a fresh ``python -c`` (CPU from the operating system's accounting of the ended
child, median of ``--repeats``): the bare interpreter, the worker's own module
(``doe/executors/child.py``), unpickling the study's run function
(``functools.partial(evaluate_with, parameters)``, i.e. importing the model and Exudyn), and
that plus one short run against two (the first run's extra cost). ``panto-doe run`` starts
its workers with the command, importing the model while it reads the study
(``study.pipeline.WORKER_PRELOAD``).

Usage::

    python benchmarks/bench_worker_start.py --repeats 5
"""

from __future__ import annotations

import argparse
import functools
import pickle
import resource
import statistics
import subprocess
import sys

from panto_doe.model.evaluate import evaluate_with
from panto_doe.model.parameters import load_parameter_set
from panto_doe.resources import DEFAULT_PARAMETER_SET

#: A short run (3 spans) of the default set.
RUN = {
    "parameter_set": DEFAULT_PARAMETER_SET,
    "overrides": {},
    "run": {"speed_kmh": 220.0, "n_spans": 3, "eval_spans": [1, 2]},
}


def child_cpu_s(code: str) -> float:
    """CPU of one fresh interpreter running ``code``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([sys.executable, "-c", code], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime


def main() -> None:
    """Print the median CPU of each case."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    fn = pickle.dumps(functools.partial(evaluate_with, load_parameter_set(DEFAULT_PARAMETER_SET)))
    load = f"import pickle; fn = pickle.loads({fn!r})"
    cases = {
        "bare interpreter": "pass",
        "worker module (child.py)": "import panto_doe.doe.executors.child",
        "unpickle the run function": load,
        "  + one short run": f"{load}; fn({RUN!r})",
        "  + two short runs": f"{load}; fn({RUN!r}); fn({RUN!r})",
    }
    print(f"CPU [s] of a fresh interpreter, median of {args.repeats}")
    for name, code in cases.items():
        times = [child_cpu_s(code) for _ in range(args.repeats)]
        print(f"{name:<28}{statistics.median(times):8.3f}")


if __name__ == "__main__":
    main()
