# The thesis' Stewart platform (Table 1, Table 2, Table 3) and the stated assumptions of
# ../shared/reference/platform-and-vehicle.md. Units are in every key; angles in degrees
# (from +x, counter-clockwise seen from above), accelerations of translation in g.
# Every key is required and unknown keys are errors.

actuators:
  # Universal joints on the base, spherical joints on the platform, all in z = 0 of their frame.
  base_radius_m: 0.2125
  base_angles_deg: [10, 110, 130, 230, 250, 350]
  platform_radius_m: 0.1625
  platform_angles_deg: [50, 70, 170, 190, 290, 310]
  # Pin-to-pin length ("Distance" of Table 1): stroke 0.250 m.
  min_length_m: 0.698
  max_length_m: 0.948

potentiometers:
  # The measurement hexapod of six linear potentiometers, interleaved with the legs.
  base_radius_m: 0.19
  base_angles_deg: [70, 170, 190, 290, 310, 50]
  platform_radius_m: 0.15
  platform_angles_deg: [110, 130, 230, 250, 350, 10]
  min_length_m: 0.65
  max_length_m: 0.95
  # Read by an ADC over [min_length_m, max_length_m]; imperfections of thesis 4.3.1.
  adc_bits: 12
  noise_sigma_m: 0.0001
  hysteresis_m: 0.0002
  dead_band_m: 0.0001
  noise_enabled: true
  hysteresis_enabled: true
  dead_band_enabled: true

platform:
  mass_kg: 5
  # Principal moments about the centre of mass, in B (Table 1).
  inertia_kgm2: [0.05127, 0.05466, 0.1046]
  center_of_mass_m: [0, 0, 0]

leg:
  cylinder_mass_kg: 1
  piston_mass_kg: 1
  cylinder_com_from_base_m: 0.25       # e1
  piston_com_from_platform_m: 0.25     # e2
  cylinder_transverse_inertia_kgm2: 0.01
  piston_transverse_inertia_kgm2: 0.01

drive:
  # 100 W AC servo CSMZ-01BA1ANM3 on a ball screw.
  rated_speed_rpm: 3000
  rated_torque_Nm: 0.318
  peak_torque_factor: 3
  screw_lead_m: 0.010
  screw_efficiency: 0.9
  top_leg_speed_mps: 0.5

encoder:
  pulses_per_rev: 2500
  counts_per_pulse: 4      # quadrature: 10000 counts/rev, 1 um of leg per count

envelope:
  # Table 2: displacement about home, top velocity, top acceleration per axis.
  x: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.3}
  y: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.3}
  z: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.5}
  roll: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  pitch: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  yaw: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  # Table 3: the minimum working space for continuous motion.
  continuous_translation_m: 0.00225
  continuous_rotation_deg: 4

controller:
  # The master's platform loop (thesis 4.4): per leg a position PID around the leg length
  # whose output is the drive's velocity command, with the setpoint's leg rate as velocity
  # feed-forward and, optionally, the inverse-dynamics forces as force feed-forward.
  period_s: 0.001
  feedback: encoder            # encoder | potentiometers (thesis 5.1 (a) and (b))
  dynamics_feedforward: true
  leg_pid:
    kp_per_s: 40               # m/s of command per m of leg error
    ki_per_s2: 400
    kd_s: 0
    derivative_filter_s: 0.002
    output_limit_mps: 0.5      # the drives' top leg speed
    anti_windup: back_calculation   # none | clamping | back_calculation
    back_calculation_gain_per_s: 20
  # Parking (after a fault or on request) moves home at this fraction of Table 2's velocity
  # and acceleration.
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
  # The simulated platform (master/hw/simulated_platform.hpp).
  velocity_loop_time_constant_s: 0.005
  limit_switch_zone_m: 0.001
  seed: 1
