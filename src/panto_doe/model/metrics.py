"""The names of the model's responses: the one list studies check their ``responses`` by.

``SimulationResult.metrics`` holds, per contact-force signal, the statistics below;
:func:`panto_doe.model.evaluate.flatten_metrics` names them ``<signal>.<statistic>``
(``total.mean_N``, ``front.std_N``) beside ``sum_std_N`` (Σ σ over the contact points, the
the paper's Table 3 response) and, on an FE line, ``uplift_at_support_max_mm``.
"""

from __future__ import annotations

#: Statistics of each contact-force signal.
STATISTICS = ("mean_N", "std_N", "max_N", "min_N", "stat_max_N", "stat_min_N", "loss_share")
#: ``front``/``rear``: the WBL88 strips; ``head``: the lumped-mass pantograph's contact.
CONTACT_SIGNALS = ("front", "rear", "head")
#: Pantographs on one line: the leading one and up to three trailing ones
#: (``run.trailing_pantographs_m``), whose contacts are prefixed ``p1_`` … ``p4_``.
MAX_PANTOGRAPHS = 4
FORCE_SIGNALS = (
    "total",
    *CONTACT_SIGNALS,
    *(f"p{i}_{c}" for i in range(1, MAX_PANTOGRAPHS + 1) for c in CONTACT_SIGNALS),
)
SUM_STD = "sum_std_N"
SUPPORT_UPLIFT = "uplift_at_support_max_mm"
METRIC_NAMES: tuple[str, ...] = (
    *(f"{signal}.{stat}" for signal in FORCE_SIGNALS for stat in STATISTICS),
    SUM_STD,
    SUPPORT_UPLIFT,  # FE line only: largest contact-wire uplift at a support
)

#: What each statistic of a contact-force signal is, in words.
STATISTIC_TEXT = {
    "mean_N": "mean F_m",
    "std_N": "standard deviation σ",
    "max_N": "maximum",
    "min_N": "minimum",
    "stat_max_N": "statistical maximum F_m + 3σ",
    "stat_min_N": "statistical minimum F_m − 3σ",
    "loss_share": "share of the window with contact lost",
}
#: What each contact-force signal is, in words (prefixed ``pN_``: the N-th pantograph's).
SIGNAL_TEXT = {
    "total": "contact force of all strips together",
    "front": "front strip's contact force",
    "rear": "rear strip's contact force",
    "head": "lumped-mass pantograph's contact force",
}


def metric_description(name: str) -> str:
    """``front.std_N`` → "standard deviation σ, front strip's contact force"."""
    if name == SUM_STD:
        return "σ_front + σ_rear: sum of σ over the contact points (the paper's Table 3)"
    if name == SUPPORT_UPLIFT:
        return "largest contact-wire uplift at a support (FE line only)"
    signal, _, statistic = name.partition(".")
    prefix, _, contact = signal.rpartition("_") if signal[:1] == "p" else ("", "", signal)
    text = f"{STATISTIC_TEXT[statistic]}, {SIGNAL_TEXT[contact]}"
    return f"{text}, pantograph {prefix[1:]}" if prefix else text
