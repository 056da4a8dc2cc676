body:
  length_m: 2.30
  width_m: 1.195
  height_m: 1.14
  ground_clearance_m: 0.10
  dry_mass_kg: 250
  mass_kg: 350
  wheelbase_m: 1.605
  track_front_m: 0.925
  track_rear_m: 0.985
  rear_overhang_m: 0.3475
tyres:
  rolling_radius_m: 0.229
  rolling_resistance_coefficient: 0.015
aero:
  drag_area_m2: 0.9
  air_density_kgpm3: 1.225
battery:
  voltage_V: 48
  capacity_Ah: 21
  internal_resistance_ohm: 0.05
motor:
  rated_power_W: 2200
  rated_voltage_V: 48
  rated_speed_rpm: 2800
  peak_torque_Nm: 15
  no_load_speed_rpm: 2850
  efficiency: 0.85
  speed_limit_taper_mps: 0.2
transmission:
  gear_ratio: 12.3
  efficiency: 0.95
brake:
  cable_slack_m: 0.005
  cable_full_travel_m: 0.05
  max_torque_Nm: 280
  cable_max_rate_mps: 0.1
  cable_time_constant_s: 0.02
  max_motor_current_A: 10
steering:
  turning_radius_m: 2.7
  max_rate_radps: 0.6
  time_constant_s: 0.1
  motor_current_per_rad_A: 40
  max_motor_current_A: 20
imu:
  position_m: [0.8, 0.0]
  accel_bias_mps2: [0.02, -0.015, 0.03]
  gyro_bias_radps: [0.001, -0.0005, 0.0008]
  accel_noise_sigma_mps2: 0.02
  gyro_noise_sigma_radps: 0.002
  accel_full_scale_mps2: 29.42
  gyro_full_scale_radps: 4.363
wheel_speeds:
  noise_sigma_mps: 0.005
  full_scale_mps: 8
laser:
  position_m: [1.95, 0.0]
  yaw_deg: 0
  min_range_m: 0.05
  max_range_m: 30
  noise_sigma_m: 0.01
ultrasonic:
  min_range_m: 0.2
  max_range_m: 5
  cone_half_angle_deg: 15
  cone_rays: 5
  noise_sigma_m: 0.01
  front_left: {position_m: [1.95, 0.45], yaw_deg: 10}
  front_right: {position_m: [1.95, -0.45], yaw_deg: -10}
  rear_left: {position_m: [-0.35, 0.45], yaw_deg: 170}
  rear_right: {position_m: [-0.35, -0.45], yaw_deg: -170}
