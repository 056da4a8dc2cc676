# The thesis' Stewart platform (Table 1, Table 2, Table 3) and the stated assumptions of
# ../shared/reference/platform-and-vehicle.md. Units are in every key; angles in degrees
# (from +x, counter-clockwise seen from above), accelerations of translation in g.
# Keys without a unit are dimensionless (fractions, ratios, counts whose unit the comment
# gives). Every key is required and unknown keys are errors. Every key: docs/configuration.md.

actuators:
  # Universal joints on the base, spherical joints on the platform, all in z = 0 of their frame.
  base_radius_m: 0.2125       # m: radius of the universal joints' circle on the base (frame A)
  base_angles_deg: [10, 110, 130, 230, 250, 350]   # deg: each joint on that circle, leg 1..6
  platform_radius_m: 0.1625   # m: radius of the spherical joints' circle on the platform (B)
  platform_angles_deg: [50, 70, 170, 190, 290, 310]  # deg: each joint on that circle, leg 1..6
  # Pin-to-pin length ("Distance" of Table 1): stroke 0.250 m.
  min_length_m: 0.698         # m: shortest leg
  max_length_m: 0.948         # m: longest leg

potentiometers:
  # The measurement hexapod of six linear potentiometers, interleaved with the legs.
  base_radius_m: 0.19         # m: as for the actuators, for the potentiometers' joints
  base_angles_deg: [70, 170, 190, 290, 310, 50]     # deg: potentiometer 1..6 on the base
  platform_radius_m: 0.15     # m
  platform_angles_deg: [110, 130, 230, 250, 350, 10]  # deg: potentiometer 1..6 on the platform
  min_length_m: 0.65          # m: shortest potentiometer
  max_length_m: 0.95          # m: longest potentiometer
  # Read by an ADC over [min_length_m, max_length_m]; imperfections of thesis 4.3.1.
  adc_bits: 12                # bits: the simulated ADC's resolution over that range
  noise_sigma_m: 0.0001       # m: standard deviation of the reading's Gaussian noise
  hysteresis_m: 0.0002        # m: width of the reading's hysteresis
  dead_band_m: 0.0001         # m: changes smaller than this do not move the reading
  noise_enabled: true         # bool: simulate the noise (--ideal-sensors switches all three off)
  hysteresis_enabled: true    # bool: simulate the hysteresis
  dead_band_enabled: true     # bool: simulate the dead band

platform:
  mass_kg: 5                  # kg: the moving platform
  # Principal moments about the centre of mass, in B (Table 1).
  inertia_kgm2: [0.05127, 0.05466, 0.1046]   # kg m^2: about x, y, z of B
  center_of_mass_m: [0, 0, 0]               # m: the centre of mass in B

leg:
  cylinder_mass_kg: 1         # kg: each leg's cylinder (on the base)
  piston_mass_kg: 1           # kg: each leg's piston (on the platform)
  cylinder_com_from_base_m: 0.25       # m: e1, the cylinder's centre of mass from its joint
  piston_com_from_platform_m: 0.25     # m: e2, the piston's centre of mass from its joint
  cylinder_transverse_inertia_kgm2: 0.01  # kg m^2: about an axis across the leg
  piston_transverse_inertia_kgm2: 0.01    # kg m^2: about an axis across the leg

drive:
  # 100 W AC servo CSMZ-01BA1ANM3 on a ball screw.
  rated_speed_rpm: 3000       # rpm: the servo motor's rated speed
  rated_torque_Nm: 0.318      # N m: its rated torque
  peak_torque_factor: 3       # dimensionless: peak torque / rated torque
  screw_lead_m: 0.010         # m: leg travel per motor revolution
  screw_efficiency: 0.9       # dimensionless: ball screw, thrust = 2 pi T efficiency / lead
  top_leg_speed_mps: 0.5      # m/s: the drives' top leg speed

encoder:
  pulses_per_rev: 2500        # pulses per motor revolution
  counts_per_pulse: 4         # counts per pulse, quadrature: 10000 counts/rev, 1 um of leg/count

envelope:
  # Table 2: displacement about home (m, deg), top velocity (m/s, deg/s), top acceleration
  # (g, deg/s^2) per axis.
  x: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.3}
  y: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.3}
  z: {displacement_m: 0.125, velocity_mps: 0.3, acceleration_g: 0.5}
  roll: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  pitch: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  yaw: {displacement_deg: 25, velocity_dps: 20, acceleration_dps2: 60}
  # Table 3: the minimum working space for continuous motion.
  continuous_translation_m: 0.00225  # m: about home, each translation axis
  continuous_rotation_deg: 4         # deg: about home, each rotation axis

controller:
  # The master's platform loop (thesis 4.4): per leg a position PID around the leg length
  # whose output is the drive's velocity command, with the setpoint's leg rate as velocity
  # feed-forward and, optionally, the inverse-dynamics forces as force feed-forward.
  period_s: 0.001              # s: the loop's period (with CANopen drives: their SYNC period)
  feedback: encoder            # encoder | potentiometers (thesis 5.1 (a) and (b))
  dynamics_feedforward: true   # bool: add the inverse-dynamics forces as force feed-forward
  leg_pid:
    kp_per_s: 40               # 1/s: m/s of command per m of leg error
    ki_per_s2: 400             # 1/s^2: m/s of command per m of leg error and second
    kd_s: 0                    # s: m/s of command per m/s of the leg's rate
    derivative_filter_s: 0.002 # s: time constant of the derivative's filter
    output_limit_mps: 0.5      # m/s: command limit, the drives' top leg speed
    anti_windup: back_calculation   # none | clamping | back_calculation
    back_calculation_gain_per_s: 20 # 1/s: anti-windup back-calculation gain
  # Parking (after a fault or on request) moves home at this fraction of Table 2's velocity
  # and acceleration.
  parking_fraction: 0.25       # dimensionless: of Table 2's velocity and acceleration
  soft_limit_margin_m: 0.002   # m: a leg this close to its stroke's end is at a soft limit (fault)
  max_following_error_m: 0.005 # m: a leg further from its setpoint is not following (fault)
  max_disagreement_m: 0.003    # m: encoder and potentiometer poses further apart disagree ...
  max_disagreement_deg: 0.6    # deg: ... in translation or in rotation (fault)
  fault_debounce_cycles: 5     # cycles: a fault condition must hold this many in a row to latch
  setpoint_timeout_s: 0.1      # s: a pose request source older than this is stale: park
  homing_cycles: 200           # cycles: potentiometer readings averaged when homing
  overrun_streak_limit: 10     # cycles: loop overruns in a row that park the platform

simulation:
  # The simulated platform (master/hw/simulated_platform.hpp).
  velocity_loop_time_constant_s: 0.005  # s: the simulated drives' velocity loops (first order)
  limit_switch_zone_m: 0.001   # m: how far before a hard stop the simulated limit switch closes
  seed: 1                      # integer: seed of the simulated sensors' noise (same seed, same run)
