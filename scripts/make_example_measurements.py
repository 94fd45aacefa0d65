"""Generate the example measurements shipped in data/, with their hidden truth.

    python scripts/make_example_measurements.py

writes data/measurements/*.csv and *.truth.yaml (what is hidden, at which magnitude, the
noise) and data/experiments/*.yaml (the experiment files the workflow reads). Rig data come
from the Exudyn rig, line tests from the full model (generators.synthetic).
"""

from __future__ import annotations

from pathlib import Path

from generators.synthetic import (
    FE_LINE_REDUCED,
    LUMPED_LINE,
    Scenario,
    write_experiment,
    write_line_experiment,
)

ROOT = Path(__file__).resolve().parents[1]
MEASUREMENTS = ROOT / "data" / "measurements"
EXPERIMENTS = ROOT / "data" / "experiments"

RIG_EXAMPLES = {
    "free_decay_friction": Scenario("free_decay", ("friction",), seed=5001),
    "free_decay_nothing_missing": Scenario("free_decay", seed=5002),
    "force_displacement_end_stop": Scenario("force_displacement", ("end_stop",), seed=5003),
    "force_displacement_friction_stiffness": Scenario(
        "force_displacement", ("friction", "stiffness"), seed=5004
    ),
}
#: stem -> (hidden effects, seed, the line generated on and analysed with)
LINE_EXAMPLES = {
    "line_test_aero_uplift": (("aero_uplift",), 5005, LUMPED_LINE),
    # the full FE line analysed on the reduced one (docs/fe_modal.md, line tests)
    "line_test_fe_head_friction": (("head_friction",), 5006, FE_LINE_REDUCED),
}


def main() -> None:
    for stem, scenario in RIG_EXAMPLES.items():
        print(write_experiment(scenario, MEASUREMENTS, EXPERIMENTS, stem))
    for stem, (effects, seed, line) in LINE_EXAMPLES.items():
        print(write_line_experiment(effects, seed, MEASUREMENTS, EXPERIMENTS, stem, line=line))


if __name__ == "__main__":
    main()
