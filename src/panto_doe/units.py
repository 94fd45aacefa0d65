"""The unit of a quantity read from its name: every name carries its unit as a suffix.

``stiffness_N_per_m`` → N/m, ``aero_uplift_coefficient_N_per_kmh2`` → N/(km/h)², ``sum_std_N``
→ N, ``total.loss_share`` → "" (a share, no unit). The one table of the project's unit
suffixes, for listings and reports.
"""

from __future__ import annotations

#: Suffix of a name → its unit as printed, longest suffixes first (``_N_per_m`` before ``_m``).
UNIT_SUFFIXES: tuple[tuple[str, str], ...] = (
    ("_N_per_kmh2", "N/(km/h)²"),
    ("_Ns2_per_m2", "N·s²/m²"),
    ("_Ns_per_m", "N·s/m"),
    ("_N_per_m3", "N/m³"),
    ("_N_per_m", "N/m"),
    ("_m_per_s2", "m/s²"),
    ("_m_per_s", "m/s"),
    ("_kg_per_m", "kg/m"),
    ("_kgm2", "kg·m²"),
    ("_Nm2", "N·m²"),
    ("_per_s", "1/s"),
    ("_deg", "°"),
    ("_kmh", "km/h"),
    ("_Hz", "Hz"),
    ("_mm", "mm"),
    ("_kg", "kg"),
    ("_N", "N"),
    ("_V", "V"),
    ("_m", "m"),
    ("_s", "s"),
)


def split_unit(name: str) -> tuple[str, str]:
    """``stiffness_N_per_m`` → ("stiffness", "N/m"); a name without a unit suffix → (name, "")."""
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix) and len(name) > len(suffix):
            return name[: -len(suffix)], unit
    return name, ""


def unit_of(name: str) -> str:
    """The unit a name's suffix gives (``""`` for a name without one: a ratio or a share)."""
    return split_unit(name)[1]


def _factors(text: str) -> dict[str, int]:
    powers: dict[str, int] = {}
    for factor in filter(None, text.split("·")):
        base, _, power = factor.partition("^")
        if base != "1":
            powers[base] = powers.get(base, 0) + int(power or 1)
    return powers


def simplified(unit: str) -> str:
    """A product-over-product unit with common factors cancelled: ``V·s^2/V`` → ``s^2``,
    ``V/V`` → ``1`` (units written as ``a·b^2/c``, the form the driven records use)."""
    numerator, _, denominator = unit.partition("/")
    powers = _factors(numerator)
    for base, power in _factors(denominator).items():
        powers[base] = powers.get(base, 0) - power

    def text(items: list[tuple[str, int]]) -> str:
        return "·".join(b if p == 1 else f"{b}^{p}" for b, p in items)

    top = text([(b, p) for b, p in powers.items() if p > 0]) or "1"
    bottom = text([(b, -p) for b, p in powers.items() if p < 0])
    return f"{top}/{bottom}" if bottom else top
