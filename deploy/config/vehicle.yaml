# The simulated electric vehicle: the thesis vehicle of Table 5 and the stated
# assumptions of ../shared/reference/platform-and-vehicle.md, plus this file's own
# assumptions, each marked. Units are in every key; angles in degrees. Frame V of the mounts:
# origin at the centre of the rear axle on the ground, x forward, y left.
# Keys without a unit are dimensionless (ratios, coefficients, counts whose unit the comment
# gives). Every key is required and unknown keys are errors. Every key: docs/configuration.md.

body:
  # Table 5.
  length_m: 2.30              # m: overall length
  width_m: 1.195              # m: overall width
  height_m: 1.14              # m: overall height
  ground_clearance_m: 0.10    # m
  dry_mass_kg: 250            # kg: without batteries
  mass_kg: 350                # kg, assumption (reference): with batteries and payload, simulated
  wheelbase_m: 1.605          # m: front to rear axle
  track_front_m: 0.925        # m: between the front wheels' centres
  track_rear_m: 0.985         # m: between the rear wheels' centres
  rear_overhang_m: 0.3475     # m, assumption: equal overhangs, (2.30 - 1.605) / 2

tyres:
  rolling_radius_m: 0.229              # m: 18x8.5-8 (reference assumption)
  rolling_resistance_coefficient: 0.015  # dimensionless, assumption: small pneumatic tyres, paved

aero:
  drag_area_m2: 0.9           # m^2, assumption: C_d * A of an open cart of 1.195 m x 1.14 m
  air_density_kgpm3: 1.225    # kg/m^3: air at sea level, 15 degC

battery:
  voltage_V: 48               # V: Table 5, open-circuit
  capacity_Ah: 21             # Ah: Table 5 says "21 A"; read as the capacity
  internal_resistance_ohm: 0.05  # ohm, assumption

motor:
  # Table 5: traction shunt motor with regeneration, 2.2 kW / 3 hp, 48 V DC, 2800 rpm.
  # Envelope: constant peak torque up to the base speed (rated power / peak torque = 1400 rpm),
  # constant power up to the rated speed, then linear to zero at the no-load speed. Top speed
  # on flat ground: 5.54 m/s.
  rated_power_W: 2200         # W: Table 5
  rated_voltage_V: 48         # V: Table 5
  rated_speed_rpm: 2800       # rpm: Table 5
  peak_torque_Nm: 15          # N m, assumption: 2 x rated (7.50 N m)
  no_load_speed_rpm: 2850     # rpm, assumption: where the torque envelope reaches zero
  efficiency: 0.85            # dimensionless, assumption: mechanical power / electrical power
  speed_limit_taper_mps: 0.2  # m/s: the controller's speed limit cuts throttle over this band

transmission:
  # A double-reduction helical gear (reference assumption).
  gear_ratio: 12.3            # dimensionless: motor speed / wheel speed
  efficiency: 0.95            # dimensionless, assumption: applied to the wheel force both ways

brake:
  # Mechanical cable to drum brakes, pulled by the brake motor. Torque is zero over the slack,
  # then linear to max_torque_Nm at full travel: 3.49 m/s^2 on 350 kg (3.64 with rolling
  # resistance). All assumptions.
  cable_slack_m: 0.005        # m: cable travel before the shoes touch (no torque)
  cable_full_travel_m: 0.05   # m: cable travel of full braking
  max_torque_Nm: 280          # N m: brake torque at full travel, summed over the drums
  cable_max_rate_mps: 0.1     # m/s: the brake motor's cable rate limit (full travel in 0.5 s)
  cable_time_constant_s: 0.02 # s: the brake motor's position loop (first-order lag)
  max_motor_current_A: 10     # A: brake motor current limit

steering:
  # Rack and pinion turned by the steering motor; the road-wheel angle follows its setpoint
  # with a first-order lag and a rate limit. Max angle: atan(wheelbase / turning radius).
  turning_radius_m: 2.7       # m: Table 5
  max_rate_radps: 0.6         # rad/s, assumption: lock to lock (61.5 deg) in 1.8 s
  time_constant_s: 0.1        # s, assumption: the road-wheel angle's first-order lag
  motor_current_per_rad_A: 40  # A/rad, assumption: current per rad of angle error
  max_motor_current_A: 20     # A, assumption: steering motor current limit

imu:
  # Assumption: mid-wheelbase on the centre line, the sensor's axes along V.
  position_m: [0.8, 0.0]      # m, x and y in V
  accel_bias_mps2: [0.02, -0.015, 0.03]      # m/s^2: accelerometer bias on x, y, z
  gyro_bias_radps: [0.001, -0.0005, 0.0008]  # rad/s: gyro bias on x, y, z
  accel_noise_sigma_mps2: 0.02   # m/s^2: accelerometer noise, standard deviation per sample
  gyro_noise_sigma_radps: 0.002  # rad/s: gyro noise, standard deviation per sample
  accel_full_scale_mps2: 29.42   # m/s^2: the accelerometer's range, +-3 g
  gyro_full_scale_radps: 4.363   # rad/s: the gyro's range, +-250 deg/s

wheel_speeds:
  noise_sigma_mps: 0.005      # m/s: wheel-speed noise, standard deviation per sample
  full_scale_mps: 8           # m/s: readings saturate at +-this

laser:
  # The front bumper's centre (equal overhangs of 0.35 m assumed).
  position_m: [1.95, 0.0]     # m, x and y in V
  yaw_deg: 0                  # deg: the beam's direction from x_V, positive left
  min_range_m: 0.05           # m: closer targets are not seen
  max_range_m: 30             # m: further targets are not seen (no echo: invalid)
  noise_sigma_m: 0.01         # m: range noise, standard deviation

ultrasonic:
  # Four sensors (reference assumption), 0.2 .. 5 m; a cone of rays, the nearest hit wins.
  min_range_m: 0.2           # m: the blind zone; a closer target reads this
  max_range_m: 5             # m: nothing within this reads invalid
  cone_half_angle_deg: 15    # deg: half the opening of each sensor's cone
  cone_rays: 5               # rays: how many rays cast across the cone
  noise_sigma_m: 0.01        # m: range noise, standard deviation
  # Each sensor's mount: position_m (m, x and y in V) and yaw_deg (deg from x_V, positive left).
  front_left: {position_m: [1.95, 0.45], yaw_deg: 10}
  front_right: {position_m: [1.95, -0.45], yaw_deg: -10}
  rear_left: {position_m: [-0.35, 0.45], yaw_deg: 170}
  rear_right: {position_m: [-0.35, -0.45], yaw_deg: -170}
