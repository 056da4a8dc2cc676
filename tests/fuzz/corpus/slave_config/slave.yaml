loop:
  rate_hz: 200
can:
  interface: vcan0
  startup_grace_s: 1.0
  timeout_scale: 1.0
  command_min_spacing_s: 0.001
throttle:
  rise_rate_per_s: 0.5
  fall_rate_per_s: 4.0
  speed_limit_mps: 5.5
brake:
  cable_slack_m: 0.005
  full_stroke_m: 0.05
  max_deceleration_mps2: 3.5
  deceleration_pid:
    kp_s2pm: 0.1
    ki_spm: 1.5
    kd_s3pm: 0.0
    derivative_filter_time_constant_s: 0.02
    back_calculation_gain_per_s: 5.0
  cable_pid:
    kp: 0.3
    ki_per_s: 4.0
    kd_s: 0.0
    derivative_filter_time_constant_s: 0.02
    back_calculation_gain_per_s: 10.0
  tracking_error_m: 0.01
  tracking_time_s: 0.8
steering:
  max_rate_radps: 0.6
  pid:
    kp: 0.3
    ki_per_s: 3.0
    kd_s: 0.0
    derivative_filter_time_constant_s: 0.02
    back_calculation_gain_per_s: 10.0
  tracking_error_rad: 0.1
  tracking_time_s: 0.5
supervisor:
  link_loss_timeout_s: 0.100
  loop_stall_timeout_s: 0.250
  controlled_stop_deceleration_mps2: 2.5
  max_brake_deceleration_mps2: 3.0
  obstacle_margin_m: 0.5
  obstacle_reaction_time_s: 0.2
  obstacle_clear_hysteresis_m: 0.1
  max_command_age_s: 0.100
  max_command_lead_s: 0.020
  max_consecutive_e2e_errors: 3
  arm_max_throttle_fraction: 0.02
  arm_min_brake_fraction: 0.2
  hold_brake_fraction: 0.6
  standstill_speed_mps: 0.05
  max_steering_angle_rad: 0.536
