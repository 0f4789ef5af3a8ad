# The salamander Pleurodeles waltl after Harischandra, Cabelguen & Ekeberg (2010),
# Front. Neurorobot. 4:112. Table 1 (segments) and Table 2 (muscles), in the paper's units;
# every key is required (model files have no defaults). Converted to SI once, at load.
# Trial files may not override anything in this file (DESIGN 10b).
body:
  # Head to tail tip. Elliptic cross-section (height x width), uniform density.
  segments:
    - {name: head,   mass_g: 2.00, length_mm: 11.0, height_mm: 11.0, width_mm: 11.0}
    - {name: neck,   mass_g: 3.00, length_mm: 10.0, height_mm: 10.0, width_mm: 21.5}
    - {name: trunk4, mass_g: 3.69, length_mm: 15.0, height_mm: 10.9, width_mm: 21.8}
    - {name: trunk3, mass_g: 5.07, length_mm: 15.0, height_mm: 12.9, width_mm: 25.8}
    - {name: trunk2, mass_g: 5.53, length_mm: 15.0, height_mm: 13.6, width_mm: 27.2}
    - {name: trunk1, mass_g: 5.45, length_mm: 15.0, height_mm: 13.1, width_mm: 26.2}
    - {name: trunk0, mass_g: 4.00, length_mm: 15.0, height_mm: 11.0, width_mm: 22.0}
    - {name: tail7,  mass_g: 0.95, length_mm: 15.0, height_mm: 14.0, width_mm: 12.0}
    - {name: tail6,  mass_g: 0.85, length_mm: 15.0, height_mm: 14.0, width_mm: 11.0}
    - {name: tail5,  mass_g: 0.75, length_mm: 15.0, height_mm: 14.0, width_mm: 10.0}
    - {name: tail4,  mass_g: 0.65, length_mm: 15.0, height_mm: 14.0, width_mm: 9.0}
    - {name: tail3,  mass_g: 0.55, length_mm: 15.0, height_mm: 14.0, width_mm: 8.0}
    - {name: tail2,  mass_g: 0.45, length_mm: 15.0, height_mm: 12.0, width_mm: 7.0}
    - {name: tail1,  mass_g: 0.35, length_mm: 15.0, height_mm: 10.0, width_mm: 6.0}
    - {name: tail0,  mass_g: 0.25, length_mm: 15.0, height_mm: 8.0,  width_mm: 5.0}
  # The trunk0 - tail7 joint's second DOF slants the tail down (passive).
  tail_pitch:
    rest_deg: 7.5
    min_deg: 5.0
    max_deg: 10.0
    stiffness_Nmm_rad: 4.4      # our choice: the trunk's intrinsic stiffness (Table 2 gamma)
    damping_Nmm_ms_rad: 0.3     # our choice: the trunk's damping (Table 2 delta)

legs:
  # Cylinders; the foot is a sphere of the shank's radius at the shank tip.
  fore:
    segment: trunk4             # 13th segment counting from the tail tip
    thigh: {mass_g: 0.70, length_mm: 13.0, diameter_mm: 3.5}
    shank: {mass_g: 0.60, length_mm: 12.0, diameter_mm: 3.5}
  hind:
    segment: trunk0             # 9th segment counting from the tail tip
    thigh: {mass_g: 0.55, length_mm: 14.0, diameter_mm: 3.0}
    shank: {mass_g: 0.45, length_mm: 12.0, diameter_mm: 3.0}
  # Hip/shoulder at the ventro-lateral edge of the segment: the point of the elliptic
  # cross-section at this angle below the lateral axis, at the segment's mid-length.
  attach_angle_below_lateral_deg: 45.0
  rest:
    thigh_elevation_deg: 14.0   # thigh above horizontal, limb perpendicular to the body
    knee_deg: 106.0             # angle between thigh and shank (180 = straight)
  range:
    protraction_deg: 55.0       # +/- from neutral
    abduction_min_deg: -30.0    # our choice (the paper gives none): down from rest
    abduction_max_deg: 45.0     # our choice: up from rest
    knee_min_deg: 80.0          # paper: elbow 80-125; our choice: the knee too
    knee_max_deg: 125.0

# Joint range stops: a one-sided spring-damper beyond each limit (our choice of values:
# stiff enough to hold a muscle at full activation within 2 degrees).
joint_stops:
  stiffness_Nmm_rad: 3000.0
  damping_Nmm_ms_rad: 20.0

# Table 2: muscle parameters; alpha, beta, gamma in N mm, delta in N mm ms.
# Pair torque (DESIGN 5): tau = alpha (Ea - Eb) - (beta (Ea + Eb) + gamma) dphi - delta dphidot.
muscles:
  protractor_retractor: {alpha_Nmm: 15.0, beta_Nmm: 2.0,  gamma_Nmm: 2.4,  delta_Nmm_ms: 0.700}
  abductor_adductor:    {alpha_Nmm: 80.0, beta_Nmm: 10.0, gamma_Nmm: 10.0, delta_Nmm_ms: 1.800}
  extensor_flexor:      {alpha_Nmm: 80.0, beta_Nmm: 12.0, gamma_Nmm: 12.2, delta_Nmm_ms: 2.000}
  trunk:                {alpha_Nmm: 75.0, beta_Nmm: 15.0, gamma_Nmm: 4.4,  delta_Nmm_ms: 0.300}
  neck_uses_trunk_row: true     # the paper gives no neck row; our choice
  tail:                 # tail7 .. tail0
    - {alpha_Nmm: 6.5, beta_Nmm: 12.0, gamma_Nmm: 4.0, delta_Nmm_ms: 0.288}
    - {alpha_Nmm: 6.0, beta_Nmm: 9.5,  gamma_Nmm: 3.7, delta_Nmm_ms: 0.252}
    - {alpha_Nmm: 5.5, beta_Nmm: 8.8,  gamma_Nmm: 3.3, delta_Nmm_ms: 0.216}
    - {alpha_Nmm: 5.0, beta_Nmm: 8.0,  gamma_Nmm: 2.9, delta_Nmm_ms: 0.180}
    - {alpha_Nmm: 4.5, beta_Nmm: 7.3,  gamma_Nmm: 2.6, delta_Nmm_ms: 0.144}
    - {alpha_Nmm: 4.0, beta_Nmm: 6.5,  gamma_Nmm: 2.2, delta_Nmm_ms: 0.108}
    - {alpha_Nmm: 3.5, beta_Nmm: 5.8,  gamma_Nmm: 1.9, delta_Nmm_ms: 0.072}
    - {alpha_Nmm: 3.0, beta_Nmm: 5.0,  gamma_Nmm: 1.5, delta_Nmm_ms: 0.036}
  extra_damping_Nmm_ms: 0.0     # a named deviation from Table 2, off (0) by default

# Ground (DESIGN 6, 16): the feet, and every axial segment along its cylinder's lowest line
# (held at the line's two ends; head, neck and trunk too, so that a body on the ground rests on
# it instead of passing through). Our own point contact:
# Hunt-Crossley normal force F = k d^1.5 (1 + 1.5 c v_in) and regularised Coulomb friction
# F_t = -mu F_n v/v_t below the transition velocity v_t, -mu F_n v/|v| above.
# A loaded foot pushed with F < mu W creeps at v_t F / (mu W): the stiction bound.
ground:
  stiffness_N_m1_5: 1.0e5
  dissipation_s_m: 3.0
  foot_friction: 1.0
  tail_friction: 0.2
  body_friction: 0.2            # head, neck, trunk: low, as the tail's (docs/decisions.md)
  transition_velocity_m_s: 0.01
  # regularised (above) or elastic: a spring-damper to a ground anchor per contact, capped at
  # mu F_n, the anchor sliding when the cap is reached (no creep; then also give
  # friction_stiffness_N_m and friction_damping_N_s_m). Explored for speed: docs/performance.md.
  friction_model: regularised
  # A foot is down when its normal force exceeds this share of body weight (DESIGN 10a).
  foot_down_threshold_body_weight: 0.02

# Water (DESIGN 6): per segment, in its own frame, F = -1/2 rho C A v|v| per axis.
water:
  density_kg_m3: 1000.0
  drag_across: 1.0              # lateral and vertical
  drag_along: 0.05              # axial
  # Buoyancy: the displaced water's weight, body weight / relative_density, at each segment's
  # centre of volume; the trunk's raised by lung_offset_mm along its dorsal axis (a righting
  # moment). 1.0 and 0: neutral at every centre of mass, no righting moment (docs/decisions.md).
  relative_density: 1.0
  lung_offset_mm: 0.0
