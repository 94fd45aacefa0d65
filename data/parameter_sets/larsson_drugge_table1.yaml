name: larsson_drugge_table1
description: >
  Schunk WBL88/X2-like single-arm pantograph with the paper's Table 1 head-suspension, frame
  and catenary values (Larsson & Drugge); every value the paper does not give is an assumption
  explained in data/model_assumptions.md and may be tuned by the calibration script.
parameters:
  head_suspension:
    preload_N: {value: 10.0, source: "assumed: not in the paper; feasibility probe (data/model_assumptions.md) found K's sign needs 5-20 N, best 9-11 N per suspension"}
    stiffness_N_per_m: {value: 1000.0, source: "Larsson & Drugge Table 1 (K)"}
    end_stop_distance_m: {value: 0.0335, source: "Larsson & Drugge Table 1 (S), counted from the preloaded top position (probe, data/model_assumptions.md)"}
    end_stop_stiffness_N_per_m: {value: 7550.0, source: "Larsson & Drugge Table 1 (K_B)"}
    viscous_damping_Ns_per_m: {value: 2.6, source: "Larsson & Drugge Table 1 (C)"}
    friction_N: {value: 0.15, source: "Larsson & Drugge Table 1 (F)"}
    friction_regularisation_velocity_m_per_s: {value: 0.002, source: "assumed: tanh regularisation of Coulomb friction; F_m and sigma converge when halved (tests/model/test_convergence.py)"}
    end_stop_smoothing_m: {value: 0.0002, source: "assumed: 0.2 mm rounding of the end-stop kink; unrounded kinks made Newton hang (data/model_assumptions.md)"}
    progressive_stiffness_N_per_m3: {value: 0.0, source: "assumed: off; the paper's law is piecewise linear (extension for the discrepancy workflow)"}
    quadratic_damping_Ns2_per_m2: {value: 0.0, source: "assumed: off; the paper's damping is viscous + friction (extension for the discrepancy workflow)"}
    top_stop_stiffness_N_per_m: {value: 100000.0, source: "assumed: stiff top stop holding the preload; 100x K so it acts as a near-rigid limit"}
  frame:
    frame_damping_Ns_per_m: {value: 63.5, source: "Larsson & Drugge Table 1 (C_F)"}
    static_uplift_N: {value: 50.0, source: "Larsson & Drugge Table 1 (static uplift force)"}
    aero_uplift_coefficient_N_per_kmh2: {value: 0.00105, source: "Larsson & Drugge Table 1 (aerodynamic uplift 0.00105 v^2, v in km/h)"}
    friction_N: {value: 0.0, source: "assumed: off; the paper models the frame damping as linear viscous only"}
    friction_regularisation_velocity_m_per_s: {value: 0.002, source: "assumed: same regularisation as the head suspension"}
    damper_lever_arm_m: {value: 0.3, source: "assumed: frame damper acts 0.3 m from the base hinge on the lower arm, i.e. near the hinge as on single-arm frames (the seed gives C_F, not where it acts; data/model_assumptions.md)"}
    lower_arm_length_m: {value: 1.6, source: "assumed: WBL88-like single-arm geometry (Larsson & Drugge Fig. 2, no numbers given)"}
    lower_arm_mass_kg: {value: 11.0, source: "assumed: steel tube arm of a single-arm pantograph"}
    lower_arm_working_angle_deg: {value: 30.0, source: "assumed: working height of about 1.9 m head-pivot height above the base hinge"}
    upper_arm_length_m: {value: 1.9, source: "assumed: WBL88-like single-arm geometry"}
    upper_arm_mass_kg: {value: 6.0, source: "assumed: light alloy upper arm"}
    upper_arm_extension_m: {value: 0.3, source: "assumed: lever of the upper arm beyond the elbow where the coupling rod acts"}
    coupling_rod_base_z_m: {value: -0.2, source: "assumed: base pivot of the coupling rod 0.2 m below the lower-arm hinge; its x is solved for a vertical head path (model/pantograph/wbl88_geometry.py)"}
    coupling_rod_mass_kg: {value: 1.5, source: "assumed: steel rod"}
    levelling_link_head_drop_m: {value: 0.12, source: "assumed: head-side link pin 0.12 m below the head pivot; the lower-arm pin is solved so the head stays level to first order (model/pantograph/wbl88_geometry.py)"}
    levelling_link_mass_kg: {value: 0.8, source: "assumed: thin rod"}
    arm_lateral_width_m: {value: 0.5, source: "assumed: lateral spread of the arm hinges (3D drawing and joint frames)"}
  head:
    mass_kg: {value: 10.576195, source: "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md"}
    roll_inertia_kgm2: {value: 1.298831, source: "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md (derived: 0.7 kgm2 at 5.7 kg, scaled with head.mass_kg)"}
    pitch_inertia_kgm2: {value: 0.371095, source: "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md (derived: 0.2 kgm2 at 5.7 kg, scaled with head.mass_kg)"}
    yaw_inertia_kgm2: {value: 1.577152, source: "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md (derived: 0.85 kgm2 at 5.7 kg, scaled with head.mass_kg)"}
    strip_spacing_m: {value: 0.5, source: "assumed: typical distance between the two carbon strips of a two-strip head"}
    strip_mass_kg: {value: 1.3, source: "assumed: feasibility probe best region 1.1-1.5 kg (data/model_assumptions.md)"}
    strip_length_m: {value: 1.2, source: "assumed: carbon strip length of a 1.8 m Scandinavian head"}
    suspension_lateral_offset_m: {value: 0.55, source: "assumed: suspensions near the strip ends; with 0.3 m stagger one suspension carries 77 % (probe, data/model_assumptions.md)"}
    strip_height_above_pivot_m: {value: 0.15, source: "assumed: strip surface above the head pivot at the top stop"}
  catenary:
    model: lumped  # the paper's two lumped masses (model/catenary/lumped.py)
    mass_kg: {value: 25.0, source: "Larsson & Drugge Table 1 (m_c)"}
    damping_Ns_per_m: {value: 5.0, source: "Larsson & Drugge Table 1 (C_c)"}
    span_length_m: {value: 60.0, source: "Trafikverket: pole spacing normally 60-65 m (data/model_assumptions.md)"}
    dropper_spacing_m: {value: 10.0, source: "assumed: 6 dropper intervals per 60 m span; Norwegian rules <= 11 m at 160-200 km/h (data/model_assumptions.md)"}
    mean_stiffness_N_per_m: {value: 2155.902, source: "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md (derived: holds the mid-span stiffness at 2100 N/m)"}
    span_stiffness_variation: {value: 0.0, source: "assumed: no smooth single-cosine part; the span variation is carried by the pole peak (probe: a smooth cosine leaves C and F without effect)"}
    pole_stiffness_peak: {value: 0.983584, source: "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md"}
    pole_peak_half_width_m: {value: 2.178411, source: "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md"}
    dropper_stiffness_variation: {value: 0.05, source: "assumed: small dropper-periodic term (Park, Han & Jang 2003 form)"}
    presag_m: {value: 0.006279, source: "calibrated: scripts/calibrate_table3.py, see data/calibration/README.md"}
    zigzag_amplitude_m: {value: 0.3, source: "Norwegian rules: stagger <= 300 mm above 200 km/h (data/model_assumptions.md)"}
    contact_stiffness_N_per_m: {value: 100000.0, source: "assumed: penalty stiffness used by the feasibility probe (data/model_assumptions.md); EN 50318 uses 50 kN/m"}
    contact_smoothing_m: {value: 0.00002, source: "assumed: 0.02 mm C1 rounding of contact onset for Newton (0.4 N of force scale)"}
    mass_variation: {value: 0.0, source: "assumed: off; Kumezawa-type span-periodic contact-wire mass variation (extension)"}
