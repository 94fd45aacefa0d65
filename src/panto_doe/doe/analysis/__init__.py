"""Analysis of designed experiments: effects, Lenth, ANOVA, response surfaces, sensitivity
(SRC/PCC/PRCC of Latin hypercubes, Sobol' indices and Morris screening of SALib samples)."""

from panto_doe.doe.analysis.anova import AnovaResult, factorial_anova, fit_ols
from panto_doe.doe.analysis.factorial import FactorialAnalysis, analyze_factorial, code_two_level
from panto_doe.doe.analysis.factorial_files import analyze_table, write_analysis
from panto_doe.doe.analysis.lenth import LenthResult, lenth
from panto_doe.doe.analysis.morris import morris_indices
from panto_doe.doe.analysis.response_surface import ResponseSurfaceResult, fit_response_surface
from panto_doe.doe.analysis.sensitivity import lhs_sensitivity
from panto_doe.doe.analysis.sobol import sobol_indices
from panto_doe.doe.analysis.two_level_effects import (
    EffectsResult,
    LostRunsWarning,
    factorial_effects,
)

#: The analyses of SALib samples by name: ``indices(data, response, design_info, seed=,
#: source=)`` returns the tables to write by file stem (``sensitivity``, ``sensitivity_s2``).
SAMPLE_ANALYSES = {"sobol": sobol_indices, "morris": morris_indices}

__all__ = [
    "SAMPLE_ANALYSES",
    "AnovaResult",
    "EffectsResult",
    "FactorialAnalysis",
    "LenthResult",
    "LostRunsWarning",
    "ResponseSurfaceResult",
    "analyze_factorial",
    "analyze_table",
    "code_two_level",
    "factorial_anova",
    "factorial_effects",
    "fit_ols",
    "fit_response_surface",
    "lenth",
    "lhs_sensitivity",
    "morris_indices",
    "sobol_indices",
    "write_analysis",
]
