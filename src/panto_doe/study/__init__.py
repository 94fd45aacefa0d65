"""Study files and the pipeline behind the ``panto-doe`` commands.

The functions carry the names of the commands: :func:`validate`, :func:`design`,
:func:`run`, :func:`report`, :func:`simulate`, :func:`analyze` (``discrepancy`` is
:func:`panto_doe.discrepancy.run_discrepancy`, called by the CLI);
:func:`load_study` reads and checks a study file.
"""

from panto_doe.study.loading import LoadedStudy, load_study, parse_study
from panto_doe.study.pipeline import RunSummary, design, report, run, validate
from panto_doe.study.tools import analyze, parse_assignments, simulate

__all__ = [
    "LoadedStudy",
    "RunSummary",
    "analyze",
    "design",
    "load_study",
    "parse_assignments",
    "parse_study",
    "report",
    "run",
    "simulate",
    "validate",
]
