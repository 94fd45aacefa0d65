"""Discrepancy workflow: find where simulation and measurement disagree, name the missing
effect, add it to the model and show the gap shrink.

Public API: :func:`run_discrepancy` (what ``panto-doe discrepancy EXPERIMENT.yaml --out DIR``
calls) and :func:`load_experiment` (raises :class:`panto_doe.errors.InputError` for bad files).
"""

from panto_doe.discrepancy.experiment import Experiment
from panto_doe.discrepancy.loading import load_experiment
from panto_doe.discrepancy.workflow import run_discrepancy

__all__ = ["Experiment", "load_experiment", "run_discrepancy"]
