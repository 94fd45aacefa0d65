"""Study files and the pipeline behind the ``panto-doe`` commands.

The functions carry the names of the commands: :func:`validate`, :func:`design`,
:func:`run`, :func:`report`, :func:`analyze`; ``simulate`` is :func:`simulate_to_folder`
(:func:`panto_doe.model.simulate` runs the model in memory, this writes a run's files to a
folder) and ``discrepancy`` :func:`panto_doe.discrepancy.run_discrepancy`, called by the CLI;
:func:`load_study` reads and checks a study file.

Each name is imported from its submodule on first use (PEP 562), so a command loads only
what it needs: ``panto-doe simulate`` does not import the study-file schema or the pipeline.
"""

from __future__ import annotations

from panto_doe.lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        "panto_doe.study.loading": ("LoadedStudy", "load_study", "parse_study"),
        "panto_doe.study.pipeline": ("RunSummary", "design", "report", "run", "validate"),
        "panto_doe.study.tools": ("analyze", "parse_assignments", "simulate_to_folder"),
    },
)
