"""The paper's Figures 8 and 9: F_m and F_m ± 3σ of the total contact force against speed.

    python scripts/figures_8_9.py [OUT_DIR]   # default results/figures_8_9

Speeds 150–300 km/h every 10 km/h (the paper: "analyses were performed within the speed range of
150 km/h to 300 km/h with an increment of 10 km/h"), 12 spans, statistics over the two
intermediate spans, of the sum of the contact forces of both strips (the paper: "the sum of the
mean contact forces between the two carbon collector strips and the catenary").

* Figure 8: the shipped parameter set (Larsson & Drugge Table 1): F_m (solid) and F_m ± 3σ (dashed).
* Figure 9: the dynamic range F_m ± 3σ for the Table 2 minimum suspension (C = 1 Ns/m,
  F = 0.1 N, dashed), Table 1 (C = 2.6 Ns/m, F = 0.15 N, solid) and the Table 2 maximum
  (C = 10 Ns/m, F = 1 N, dash-dotted); all else as Table 1.

Both mark the X2 design speed 210 km/h. Writes ``figure_8.{png,svg}``, ``figure_9.{png,svg}``
and ``figures_8_9.csv`` (one row per suspension and speed) to OUT_DIR. Runs go through the
DOE runner with 2 workers and a cache in ``OUT_DIR/cache`` (a rerun plots from the cache; the
cache salt is the model source and the parameter set, so a changed model recomputes).

References
----------
Larsson, T. & Drugge, L., "Dynamic behaviour of pantographs due to different wear
situations", Luleå University of Technology, Figs. 8–9, eq. (1).
"""

from __future__ import annotations

import argparse
import hashlib
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from panto_doe.doe.runner import run_batch
from panto_doe.figure_files import new_figure, save_figure
from panto_doe.io import atomic_write_text
from panto_doe.model import evaluate, load_parameter_set
from panto_doe.model.parameters import PARAMETER_SET_DIR

REPO = Path(__file__).resolve().parents[1]
PARAMETER_SET = "larsson_drugge_table1"
SPEEDS_KMH = tuple(float(v) for v in range(150, 301, 10))
X2_DESIGN_SPEED_KMH = 210.0  # seed: "The train has a design speed of 210 km/h"
N_SPANS, EVAL_SPANS = 12, (5, 7)  # seed: 12 spans, the two intermediate ones evaluated
C_PATH, F_PATH = "head_suspension.viscous_damping_Ns_per_m", "head_suspension.friction_N"
#: Figure 9's suspensions: label → (C [Ns/m], F [N], line style); None = the parameter set's.
SUSPENSIONS = {
    "Table 2 minimum (C = 1 Ns/m, F = 0.1 N)": (1.0, 0.1, "--"),
    "Table 1": (None, None, "-"),
    "Table 2 maximum (C = 10 Ns/m, F = 1 N)": (10.0, 1.0, "-."),
}


def sweep_runs() -> tuple[list[dict], list[str]]:
    """evaluate() inputs and run ids for every suspension × speed."""
    runs, ids = [], []
    for label, (c, f, _) in SUSPENSIONS.items():
        overrides = {} if c is None else {C_PATH: c, F_PATH: f}
        for v in SPEEDS_KMH:
            runs.append(
                {
                    "parameter_set": PARAMETER_SET,
                    "overrides": overrides,
                    "run": {
                        "speed_kmh": v,
                        "n_spans": N_SPANS,
                        "eval_spans": list(EVAL_SPANS),
                    },
                }
            )
            ids.append(f"{label} @ {v:g}")
    return runs, ids


def cache_salt() -> dict[str, str]:
    """Model source and parameter-set file digests (the inputs name the set, not its values)."""
    digest = hashlib.sha256()
    for path in sorted((REPO / "src" / "panto_doe" / "model").glob("*.py")):
        digest.update(path.name.encode() + path.read_bytes())
    yaml_bytes = (PARAMETER_SET_DIR / f"{PARAMETER_SET}.yaml").read_bytes()
    return {
        "model_sha256": digest.hexdigest(),
        "parameters_sha256": hashlib.sha256(yaml_bytes).hexdigest(),
    }


def sweep_table(table: pd.DataFrame) -> pd.DataFrame:
    """One row per suspension and speed: C, F, F_m, σ, F_m ± 3σ, loss share, status."""
    p = load_parameter_set(PARAMETER_SET)
    rows = []
    for i, (label, (c, f, _)) in enumerate(SUSPENSIONS.items()):
        for j, v in enumerate(SPEEDS_KMH):
            r = table.iloc[i * len(SPEEDS_KMH) + j]
            rows.append(
                {
                    "suspension": label,
                    "C_Ns_per_m": p.head_suspension.viscous_damping_Ns_per_m if c is None else c,
                    "F_N": p.head_suspension.friction_N if f is None else f,
                    "speed_kmh": v,
                    "mean_N": r.get("total.mean_N", np.nan),
                    "std_N": r.get("total.std_N", np.nan),
                    "stat_max_N": r.get("total.stat_max_N", np.nan),
                    "stat_min_N": r.get("total.stat_min_N", np.nan),
                    "loss_share": r.get("total.loss_share", np.nan),
                    "sum_std_N": r.get("sum_std_N", np.nan),
                    "status": r["status"],
                }
            )
    return pd.DataFrame(rows)


def _design_speed(ax) -> None:
    ax.axvline(X2_DESIGN_SPEED_KMH, color="0.4", lw=1.0)
    ax.text(
        X2_DESIGN_SPEED_KMH + 2,
        0.98,
        "X2 design speed",
        transform=ax.get_xaxis_transform(),
        rotation=90,
        va="top",
        color="0.4",
        fontsize=8,
    )


def figure_8(data: pd.DataFrame, out_dir: Path) -> list[Path]:
    """The paper's Fig. 8: Table 1, F_m (−) and F_m ± 3σ (−−) against speed."""
    d = data[data["suspension"] == "Table 1"]
    fig = new_figure((6.4, 4.2))
    ax = fig.subplots()
    ax.plot(d["speed_kmh"], d["mean_N"], "k-", label="F_m")
    ax.plot(d["speed_kmh"], d["stat_max_N"], "k--", label="F_m ± 3σ")
    ax.plot(d["speed_kmh"], d["stat_min_N"], "k--")
    ax.axhline(0.0, color="0.7", lw=0.8)
    _design_speed(ax)
    ax.set(
        xlabel="speed [km/h]",
        ylabel="contact force, sum of both strips [N]",
        title="Fig. 8 (Larsson & Drugge): mean force and dynamic range, Table 1",
    )
    ax.legend()
    return save_figure(fig, out_dir / "figure_8")


def figure_9(data: pd.DataFrame, out_dir: Path) -> list[Path]:
    """The paper's Fig. 9: F_m ± 3σ for the Table 2 minimum, Table 1 and Table 2 maximum."""
    fig = new_figure((6.4, 4.2))
    ax = fig.subplots()
    for label, (_, _, style) in SUSPENSIONS.items():
        d = data[data["suspension"] == label]
        ax.plot(d["speed_kmh"], d["stat_max_N"], "k" + style, label=label)
        ax.plot(d["speed_kmh"], d["stat_min_N"], "k" + style)
    ax.axhline(0.0, color="0.7", lw=0.8)
    _design_speed(ax)
    ax.set(
        xlabel="speed [km/h]",
        ylabel="F_m ± 3σ, sum of both strips [N]",
        title="Fig. 9 (Larsson & Drugge): contact force dynamic range",
    )
    ax.legend(fontsize=8)
    return save_figure(fig, out_dir / "figure_9")


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: run the sweeps, write the CSV and both figures."""
    parser = argparse.ArgumentParser(description="The paper's Figures 8 and 9")
    parser.add_argument("out_dir", nargs="?", type=Path, default=REPO / "results" / "figures_8_9")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    start = time.perf_counter()
    runs, ids = sweep_runs()
    table = run_batch(
        evaluate,
        runs,
        run_ids=ids,
        workers=args.workers,
        timeout_s=600.0,
        cache_dir=args.out_dir / "cache",
        cache_salt=cache_salt(),
        progress=False,
    )
    data = sweep_table(table)
    atomic_write_text(args.out_dir / "figures_8_9.csv", data.to_csv(index=False))
    paths = [
        args.out_dir / "figures_8_9.csv",
        *figure_8(data, args.out_dir),
        *figure_9(data, args.out_dir),
    ]
    with pd.option_context("display.width", 160, "display.max_rows", 100):
        print(data.drop(columns=["C_Ns_per_m", "F_N"]).round(2).to_string(index=False))
    failed = int((data["status"] != "ok").sum())
    print(f"{failed} failed runs; wrote " + ", ".join(str(p) for p in paths))
    print(f"wall {time.perf_counter() - start:.0f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
