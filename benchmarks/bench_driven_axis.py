"""CPU time of the driven kind (inverse dynamics) on a 25 000-sample positioning-axis record.

The record: ``tests/discrepancy/positioning_axis.py`` (95.1 kg, 203.5 N s/m, Coulomb
friction 20.4 N, 1 kHz, encoder steps of 1 µm), analysed with the experiment file of
``tests/discrepancy/test_positioning_axis.py`` (mass and viscous damping refitted, no
friction declared). Each code version runs in its own process; the CPU time
(``time.process_time``) of ``diagnose`` is printed with the verdict, side by side:

    python benchmarks/bench_driven_axis.py                       # this checkout
    python benchmarks/bench_driven_axis.py --baseline-src OTHER/src   # and another checkout
    python benchmarks/bench_driven_axis.py --samples 8000 --coulomb-N 0 --baseline-src OTHER/src

``--baseline-src`` is the ``src`` folder of another checkout (e.g. main's) put first on
``sys.path`` of its process. CPU time, not wall time: the machine may be shared.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHILD = r"""
import importlib.util, json, sys, time
from pathlib import Path
import pandas as pd, yaml
spec = importlib.util.spec_from_file_location("positioning_axis", sys.argv[1])
axis = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = axis
spec.loader.exec_module(axis)
from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.workflow import diagnose
folder = Path(sys.argv[2])
rec = axis.record(axis.Axis(coulomb_N=float(sys.argv[5])), int(sys.argv[3]), n=int(sys.argv[4]))
cols = ("time_s", "force_N", "position_m")
pd.DataFrame({c: rec[c] for c in cols}).to_csv(folder / "axis.csv", index=False)
doc = {"kind": "driven", "data": "axis.csv",
       "system": {"mass_kg": 90.0, "stiffness_N_per_m": 0.0,
                  "viscous_damping_Ns_per_m": 150.0, "friction_N": 0.0},
       "refit": ["mass_kg", "viscous_damping_Ns_per_m"],
       "sensor": {"bias_fraction": 0.02, "drift_fraction": 0.0}}
(folder / "axis.yaml").write_text(yaml.safe_dump(doc), "utf-8")
exp = load_experiment(folder / "axis.yaml")
t0 = time.process_time()
_case, out = diagnose(exp)
cpu = time.process_time() - t0
chosen = out.chosen.result.values if out.chosen else {}
print(json.dumps({"cpu_s": cpu, "verdict": out.verdict,
                  "named": out.chosen.name if out.chosen else None,
                  "fitted": {k: round(v, 3) for k, v in chosen.items()}}))
"""


def run(src: Path, seed: int, samples: int, coulomb_N: float) -> dict:
    """Analyse the record in a fresh process with ``src`` first on its path."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(
            [
                sys.executable,
                "-c",
                CHILD,
                str(ROOT / "tests" / "discrepancy" / "positioning_axis.py"),
                tmp,
                str(seed),
                str(samples),
                str(coulomb_N),
            ],
            env=env,
            check=True,
            capture_output=True,
            text=True,
        )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline-src", type=Path, default=None)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--samples", type=int, default=25_000)
    parser.add_argument("--coulomb-N", type=float, default=20.4, help="0: the control")
    args = parser.parse_args()
    how = (args.seed, args.samples, args.coulomb_N)
    rows = {"this checkout": run(ROOT / "src", *how)}
    if args.baseline_src is not None:
        rows["baseline"] = run(args.baseline_src.resolve(), *how)
    for label, row in rows.items():
        print(f"{label:14s} CPU {row['cpu_s']:7.1f} s  {row['verdict']:15s} {row['named']}")
        print(f"{'':14s} {row['fitted']}")
    if "baseline" in rows:
        ratio = rows["baseline"]["cpu_s"] / rows["this checkout"]["cpu_s"]
        print(f"baseline / this checkout CPU: {ratio:.1f}x")


if __name__ == "__main__":
    main()
