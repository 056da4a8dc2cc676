actuators:
  base_radius_m: 0.2125
  base_angles_deg: [10, 110, 130, 230, 250, 350]
  platform_radius_m: 0.1625
  platform_angles_deg: [50, 70, 170, 190, 290, 310]
  min_length_m: 0.698
  max_length_m: 0.948
potentiometers:
  base_radius_m: 0.19
  base_angles_deg: [70, 170, 190, 290, 310, 50]
  platform_radius_m: 0.15
  platform_angles_deg: [110, 130, 230, 250, 350, 10]
  min_length_m: 0.65
  max_length_m: 0.95
  adc_bits: 12
  noise_sigma_m: 0.0001
  hysteresis_m: 0.0002
  dead_band_m: 0.0001
  noise_enabled: true
  hysteresis_enabled: true
  dead_band_enabled: true
platform:
  mass_kg: 5
  inertia_kgm2: [0.05127, 0.05466, 0.1046]
  center_of_mass_m: [0, 0, 0]
leg:
  cylinder_mass_kg: 1
  piston_mass_kg: 1
  cylinder_com_from_base_m: 0.25
  piston_com_from_platform_m: 0.25
  cylinder_transverse_inertia_kgm2: 0.01
  piston_transverse_inertia_kgm2: 0.01
drive:
  rated_speed_rpm: 3000
  rated_torque_Nm: 0.318
  peak_torque_factor: 3
  screw_lead_m: 0.010
  screw_efficiency: 0.9
  top_leg_speed_mps: 0.5
encoder:
  pulses_per_rev: 2500
  counts_per_pulse: 4
envelope:
  x: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.3}
  y: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.3}
  z: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.5}
  roll: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  pitch: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  yaw: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  continuous_translation_m: 0.00225
  continuous_rotation_deg: 4
controller:
  period_s: 0.001
  feedback: encoder
  dynamics_feedforward: true
  leg_pid:
    kp_per_s: 40
    ki_per_s2: 400
    kd_s: 0
    derivative_filter_s: 0.002
    output_limit_mps: 0.5
    anti_windup: back_calculation
    back_calculation_gain_per_s: 20
  parking_fraction: 0.25
  soft_limit_margin_m: 0.002
  max_following_error_m: 0.005
  max_disagreement_m: 0.003
  max_disagreement_deg: 0.6
  fault_debounce_cycles: 5
  setpoint_timeout_s: 0.1
  homing_cycles: 200
  overrun_streak_limit: 10
simulation:
  velocity_loop_time_constant_s: 0.005
  limit_switch_zone_m: 0.001
  seed: 1
