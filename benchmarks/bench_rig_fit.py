"""CPU of a rig diagnosis and its verdicts, before → after, on the same records.

The records are the independent generator's (``scripts/sensor_scores.py generate``); each
tree analyses them with its own interpreter (``sensor_scores.py analyse`` records the CPU
time of ``diagnose`` per record, ``time.process_time`` in the worker), and this script puts
the two CSVs side by side: CPU per record and its ratio, verdict, named effect and fitted
values, and whether the verdict and name agree. Summary: median and total CPU ratio,
agreement counts. Run both analyses at the same time (same machine load)::

    python scripts/sensor_scores.py generate --out /tmp/rec --seeds 2
    OLD_CHECKOUT/.venv/bin/python scripts/sensor_scores.py analyse /tmp/rec --csv before.csv
    .venv/bin/python scripts/sensor_scores.py analyse /tmp/rec --csv after.csv
    .venv/bin/python benchmarks/bench_rig_fit.py before.csv after.csv
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

SHOWN = ("cpu_s", "verdict", "named", "values")


def side_by_side(before: pd.DataFrame, after: pd.DataFrame) -> pd.DataFrame:
    """One row per record both analysed: the :data:`SHOWN` columns of each, the CPU ratio
    before/after and whether verdict and named effect agree."""
    cols = ["stem", *SHOWN]
    both = before[cols].merge(after[cols], on="stem", suffixes=("_before", "_after"))
    both["speedup"] = both["cpu_s_before"] / both["cpu_s_after"]
    both["same_verdict"] = both["verdict_before"] == both["verdict_after"]
    both["same_name"] = both["named_before"] == both["named_after"]
    return both


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path, help="sensor_scores.py analyse CSV of the old tree")
    parser.add_argument("after", type=Path, help="... of the new tree")
    args = parser.parse_args()
    read = {"keep_default_na": False}
    both = side_by_side(pd.read_csv(args.before, **read), pd.read_csv(args.after, **read))
    with pd.option_context("display.width", 250, "display.max_colwidth", 60):
        print(both.round(2).to_string(index=False))
    print(
        f"\n{len(both)} records: CPU per record median {both['cpu_s_before'].median():.1f} → "
        f"{both['cpu_s_after'].median():.1f} s; speedup median "
        f"{np.median(both['speedup']):.2f}×, total "
        f"{both['cpu_s_before'].sum() / both['cpu_s_after'].sum():.2f}×; same verdict "
        f"{int(both['same_verdict'].sum())}/{len(both)}, same named effect "
        f"{int(both['same_name'].sum())}/{len(both)}"
    )


if __name__ == "__main__":
    main()
