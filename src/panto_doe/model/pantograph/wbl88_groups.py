"""The WBL88's parameter groups ``frame`` and ``head`` (``head_suspension``:
:class:`panto_doe.model.suspension.HeadSuspension`).

A leaf: the geometry (:mod:`.wbl88_geometry`) and the builder (:mod:`.wbl88`) both read
these dataclasses, and neither is imported here.
"""

from __future__ import annotations

from dataclasses import dataclass

from panto_doe.model.fields import any_sign, nonneg, positive


@dataclass(frozen=True)
class Frame:
    """Frame (lower arm, upper arm, coupling rod, head-levelling link) and its forces."""

    frame_damping_Ns_per_m: float = nonneg()
    static_uplift_N: float = nonneg()
    aero_uplift_coefficient_N_per_kmh2: float = any_sign()
    friction_N: float = nonneg()
    friction_regularisation_velocity_m_per_s: float = positive()
    damper_lever_arm_m: float = positive()
    lower_arm_length_m: float = positive()
    lower_arm_mass_kg: float = positive()
    lower_arm_working_angle_deg: float = any_sign()
    upper_arm_length_m: float = positive()
    upper_arm_mass_kg: float = positive()
    upper_arm_extension_m: float = positive()
    coupling_rod_base_z_m: float = any_sign()
    coupling_rod_mass_kg: float = positive()
    levelling_link_head_drop_m: float = positive()
    levelling_link_mass_kg: float = positive()
    arm_lateral_width_m: float = positive()


@dataclass(frozen=True)
class Head:
    """Head frame and the two collector strips."""

    mass_kg: float = positive()
    roll_inertia_kgm2: float = positive()
    pitch_inertia_kgm2: float = positive()
    yaw_inertia_kgm2: float = positive()
    strip_spacing_m: float = positive()
    strip_mass_kg: float = positive()
    strip_length_m: float = positive()
    suspension_lateral_offset_m: float = positive()
    strip_height_above_pivot_m: float = positive()
