# teleop-slave: the 200 Hz loop on the vehicle's computer, its CAN layer, the
# actuator loops and the safety supervisor. SI units in every key; keys without a unit are
# dimensionless (fractions, counts, gains whose unit the comment gives). Every key is required
# and unknown keys are errors. The bound of each safety-relevant key and the reason for it:
# slave/README.md (configuration bounds); every key: docs/configuration.md.

loop:
  rate_hz: 200              # Hz: the control loop's rate (CAN in, supervisor, loops, CAN out)

can:
  interface: vcan0          # interface name: the default for --can; a vehicle uses can0
  startup_grace_s: 1.0      # s: the ECUs may boot up to this long after the slave
  timeout_scale: 1.0        # dimensionless: protocol timeouts x this; > 1 only for slow test hosts
  command_min_spacing_s: 0.001  # s: least time between two frames of one actuator command id

throttle:
  rise_rate_per_s: 0.5      # throttle fraction per s while opening: 0 -> full throttle in 2 s
  fall_rate_per_s: 4.0      # throttle fraction per s while closing
  speed_limit_mps: 5.5      # m/s: the DriveCommand's speed limit, about the top speed (Table 5)

brake:
  cable_slack_m: 0.005      # m: the drum brakes' cable slack (see vehicle.yaml)
  full_stroke_m: 0.05       # m: the BrakeCommand's full stroke (brake fraction 1)
  max_deceleration_mps2: 3.5  # m/s^2: the deceleration full braking gives (the loop's feed-forward)
  # The controlled stop's deceleration loop on the IMU: m/s^2 of deceleration error -> brake
  # fraction.
  deceleration_pid:
    kp_s2pm: 0.1            # s^2/m: brake fraction per m/s^2 of error
    ki_spm: 1.5             # s/m: brake fraction per m/s^2 of error and second
    kd_s3pm: 0.0            # s^3/m: brake fraction per m/s^3 of the measurement's rate
    derivative_filter_time_constant_s: 0.02  # s: the derivative's first-order filter
    back_calculation_gain_per_s: 5.0         # 1/s: anti-windup back-calculation gain
  # The cable position loop: m of cable error -> m of commanded cable (setpoint fed forward).
  cable_pid:
    kp: 0.3                 # dimensionless: m of command per m of error
    ki_per_s: 4.0           # 1/s: m of command per m of error and second
    kd_s: 0.0               # s: m of command per m/s of the measurement's rate
    derivative_filter_time_constant_s: 0.02  # s: the derivative's first-order filter
    back_calculation_gain_per_s: 10.0        # 1/s: anti-windup back-calculation gain
  tracking_error_m: 0.01    # m: a cable further from its setpoint than this ...
  tracking_time_s: 0.8      # s: ... for longer than this is a tracking fault

steering:
  max_rate_radps: 0.6       # rad/s: setpoint rate limit, the steering motor's rate (vehicle.yaml)
  # The road-wheel angle loop: rad of angle error -> rad of commanded angle (setpoint fed
  # forward).
  pid:
    kp: 0.3                 # dimensionless: rad of command per rad of error
    ki_per_s: 3.0           # 1/s: rad of command per rad of error and second
    kd_s: 0.0               # s: rad of command per rad/s of the measurement's rate
    derivative_filter_time_constant_s: 0.02  # s: the derivative's first-order filter
    back_calculation_gain_per_s: 10.0        # 1/s: anti-windup back-calculation gain
  tracking_error_rad: 0.1   # rad: a road-wheel angle further from its setpoint than this ...
  tracking_time_s: 0.5      # s: ... for longer than this is a tracking fault

supervisor:
  link_loss_timeout_s: 0.100     # s: no valid command for this long: link loss, controlled stop
  loop_stall_timeout_s: 0.250    # s: a cycle this late after the one before: stop (x timeout_scale)
  controlled_stop_deceleration_mps2: 2.5  # m/s^2: the controlled (link-loss) stop's deceleration
  max_brake_deceleration_mps2: 3.0  # m/s^2: what full braking reaches at least (stopping distance)
  obstacle_margin_m: 0.5         # m: the distance kept to an obstacle
  obstacle_reaction_time_s: 0.2  # s: sensor, CAN and cable latency the stopping distance adds
  obstacle_clear_hysteresis_m: 0.1  # m: how much further an obstacle must be before its stop ends
  max_command_age_s: 0.100       # s: an older driver-controls sample is not acted on
  max_command_lead_s: 0.020      # s: a sample stamped further in the future is not acted on
  max_consecutive_e2e_errors: 3  # frames: E2E (counter, CRC) errors in a row from an ECU: CAN fault (a good frame between takes back half an error)
  arm_max_throttle_fraction: 0.02  # throttle fraction: the safe first command's throttle at most
  arm_min_brake_fraction: 0.2    # brake fraction: the safe first command's brake at least
  hold_brake_fraction: 0.6       # brake fraction: held in standby and at standstill
  standstill_speed_mps: 0.05     # m/s: below this the vehicle stands still (a reset may clear)
  max_steering_angle_rad: 0.536  # rad: the road-wheel angle limit (the contract's is 0.55)
