"""Design of experiments, generic: factors, designs, diagnostics and analysis.

This package knows nothing of pantographs: it works on any simulator or laboratory data
given as factor settings and responses.

The names below are imported lazily (PEP 562), so a process that needs only the runner
(``panto_doe.doe.runner``), such as a Dask or local worker, does not pay for importing
statsmodels and matplotlib.
"""

from __future__ import annotations

from panto_doe.lazy import lazy_exports

_EXPORTS = {
    "panto_doe.doe.analysis": (
        "FactorialAnalysis",
        "analyze_factorial",
        "analyze_table",
        "factorial_anova",
        "factorial_effects",
        "fit_response_surface",
        "lenth",
        "lhs_sensitivity",
        "write_analysis",
    ),
    "panto_doe.doe.designs": (
        "Design",
        "box_behnken",
        "ccd_alpha",
        "central_composite",
        "fold_over",
        "fractional_factorial",
        "full_factorial_2level",
        "general_full_factorial",
        "latin_hypercube",
        "minimum_aberration_generators",
        "plackett_burman",
    ),
    "panto_doe.doe.diagnostics": ("column_correlations", "d_efficiency", "min_distance", "vif"),
    "panto_doe.doe.factors": ("Factor",),
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
