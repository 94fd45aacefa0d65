"""Experiment kinds are a registry (``kinds.EXPERIMENT_KINDS``): the workflow branches on
no kind, and a kind registered by one line is loaded, checked, listed and diagnosed."""

from __future__ import annotations

import ast
import dataclasses
import re
from pathlib import Path

import pytest

from panto_doe.discrepancy import workflow
from panto_doe.discrepancy.candidates import candidate_names
from panto_doe.discrepancy.experiment import load_rig
from panto_doe.discrepancy.kind import ExperimentKind
from panto_doe.discrepancy.kinds import EXPERIMENT_KINDS
from panto_doe.discrepancy.loading import load_experiment
from panto_doe.discrepancy.rig_kind import rig_case
from panto_doe.errors import InputError
from panto_doe.resources import experiments_dir


def _compared_names(tree: ast.AST) -> list[str]:
    """Every ``….kind`` attribute and every string constant that a comparison reads."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            for side in (node.left, *node.comparators):
                if isinstance(side, ast.Attribute) and side.attr == "kind":
                    found.append("attribute kind")
                if isinstance(side, ast.Constant) and isinstance(side.value, str):
                    found.append(side.value)
    return found


def test_the_workflow_branches_on_no_kind() -> None:
    tree = ast.parse(Path(workflow.__file__).read_text(encoding="utf-8"))
    compared = _compared_names(tree)
    assert "attribute kind" not in compared
    assert not set(compared) & set(EXPERIMENT_KINDS)


def test_the_finder_sees_a_branch_on_kind() -> None:
    assert _compared_names(ast.parse('if exp.kind == "driven": pass')) == [
        "attribute kind",
        "driven",
    ]


def test_an_unknown_kind_lists_the_registered_ones(tmp_path: Path) -> None:
    path = tmp_path / "e.yaml"
    path.write_text("kind: free_decy\n", encoding="utf-8")
    with pytest.raises(InputError) as caught:
        load_experiment(path)
    assert caught.value.field == "kind" and caught.value.allowed == ", ".join(EXPERIMENT_KINDS)


def _toy_kind() -> ExperimentKind:
    """A kind declared in one place: the free-decay rig under another name."""

    def load(path: Path, raw: dict):
        return dataclasses.replace(load_rig(path, {**raw, "kind": "free_decay"}), kind="toy")

    def build_case(exp):
        return rig_case(dataclasses.replace(exp, kind="free_decay"))

    rig = EXPERIMENT_KINDS["free_decay"]
    return ExperimentKind(name="toy", load=load, build_case=build_case, candidates=rig.candidates)


def test_a_registered_kind_is_loaded_checked_and_diagnosed(tmp_path, monkeypatch) -> None:
    """One registration line is all a new kind needs: the loader, ``candidates:`` and the
    workflow read it from the registry."""
    monkeypatch.setitem(EXPERIMENT_KINDS, "toy", _toy_kind())
    shipped = experiments_dir() / "free_decay_friction.yaml"
    text = re.sub(
        r"data: (\S+)",
        lambda m: f"data: {(shipped.parent / m.group(1)).resolve()}",
        shipped.read_text(encoding="utf-8"),
    ).replace("kind: free_decay", "kind: toy")
    path = tmp_path / "toy.yaml"
    path.write_text(text + "candidates: [friction]\n", encoding="utf-8")
    assert "friction" in candidate_names("toy")
    exp = load_experiment(path)
    assert exp.kind == "toy" and exp.candidates == ("friction",)
    _case, outcome = workflow.diagnose(exp)
    assert outcome.verdict == "explained" and outcome.chosen.name == "friction"
    path.write_text(text + "candidates: [frictoin]\n", encoding="utf-8")
    with pytest.raises(InputError, match="kind toy"):
        load_experiment(path)
