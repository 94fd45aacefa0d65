"""``panto-doe list``: every listing reads the registry that defines it (shipped files,
design types, metric names, the effect library, a parameter set's paths), and each
subcommand's --help shows its own examples."""

from __future__ import annotations

import pytest
from cli_helpers import run_cli

from panto_doe.cli import EXAMPLES, EXIT_BAD_INPUT, EXIT_OK, LISTS
from panto_doe.discrepancy.candidates import KINDS, candidate_names
from panto_doe.doe.designs.registry import DESIGN_TYPES
from panto_doe.model.metrics import METRIC_NAMES
from panto_doe.model.parameters import list_parameter_sets, load_parameter_set
from panto_doe.resources import shipped_experiments, shipped_studies


def _listed(what: str, *extra: str) -> list[list[str]]:
    """The rows of ``panto-doe list what`` split into columns (two or more spaces)."""
    code, out, err = run_cli(["list", what, *extra])
    assert code == EXIT_OK, err
    lines = out.splitlines()
    assert len(lines) >= 2, out
    return [[cell.strip() for cell in line.split("  ") if cell.strip()] for line in lines[1:]]


@pytest.mark.parametrize(
    ("what", "expected"),
    [
        ("studies", lambda: set(shipped_studies())),
        ("experiments", lambda: set(shipped_experiments())),
        ("parameter-sets", lambda: set(list_parameter_sets())),
        ("designs", lambda: set(DESIGN_TYPES)),
        ("effects", lambda: {n for k in KINDS for n in candidate_names(k)}),
    ],
)
def test_every_registered_name_is_listed_once(what, expected):
    names = [row[0] for row in _listed(what)]
    assert sorted(names) == sorted(expected())


def test_responses_are_the_metric_names_with_units():
    rows = {row[0]: row for row in _listed("responses")}
    plain = [n for n in METRIC_NAMES if not (n[:1] == "p" and n[1].isdigit()) or n[:3] == "p1_"]
    assert set(plain) <= set(rows)
    assert rows["sum_std_N"][1] == "N"
    assert rows["front.std_N"][1:] == ["N", "standard deviation σ, front strip's contact force"]
    assert rows["uplift_at_support_max_mm"][1] == "mm"


@pytest.mark.parametrize("name", ["larsson_drugge_table1", "en50318_2002_reference"])
def test_parameters_lists_every_path_with_unit_value_and_source(name):
    parameters = load_parameter_set(name)
    code, out, err = run_cli(["list", "parameters", name])
    assert code == EXIT_OK, err
    lines = {line.split()[0]: line for line in out.splitlines()[1:]}
    assert set(lines) == set(parameters.to_dict())
    for path, value in parameters.to_dict().items():
        assert parameters.source(path) in lines[path]
        if isinstance(value, float):
            assert f"{value:g}" in lines[path].split()
    stiffness = (
        lines.get("head_suspension.stiffness_N_per_m")
        or lines["lumped_pantograph.stiffnesses_N_per_m"]
    )
    assert " N/m " in stiffness


def test_parameters_defaults_to_the_default_set():
    assert _listed("parameters") == _listed("parameters", "larsson_drugge_table1")


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["list", "parameters", "nosuch"], "larsson_drugge_table1"),
        (["list", "studies", "larsson_drugge_table1"], "list studies"),
        (["list", "nothing"], "invalid choice"),
    ],
)
def test_bad_list_arguments_exit_2_naming_what_is_allowed(argv, needle):
    code, _, err = run_cli(argv)
    assert code == EXIT_BAD_INPUT
    assert needle in err


@pytest.mark.parametrize("what", LISTS)
def test_every_listing_prints_a_header_and_rows(what):
    code, out, err = run_cli(["list", what])
    assert code == EXIT_OK, err
    header, *rows = out.splitlines()
    assert header.split()[0] in {
        "study",
        "parameter",
        "experiment",
        "effect",
        "design",
        "response",
        "path",
    }
    assert rows
    assert all(len(r.split("  ")) >= 2 for r in rows)


@pytest.mark.parametrize("command", sorted(EXAMPLES))
def test_each_subcommand_help_shows_its_own_examples(command):
    code, out, _ = run_cli([command, "--help"])
    assert code == EXIT_OK
    examples = out[out.index("examples:") : out.index("exit codes:")]
    shown = [line.split()[1] for line in examples.splitlines() if line.strip().startswith("panto")]
    assert shown and set(shown) == {command}, examples  # no other command's example


def test_the_global_help_shows_one_example_of_each_command():
    code, out, _ = run_cli(["--help"])
    assert code == EXIT_OK
    examples = out[out.index("examples:") : out.index("exit codes:")]
    shown = [line.split()[1] for line in examples.splitlines() if line.strip().startswith("panto")]
    assert sorted(shown) == sorted(EXAMPLES)
