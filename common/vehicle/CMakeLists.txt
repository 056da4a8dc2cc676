# The simulated vehicle's physics and sensors: longitudinal dynamics, drum brakes,
# steering rack, kinematic bicycle, IMU, wheel speeds, range sensors ray-cast against a world
# of obstacles, the ride model (the thesis' half car, section 4.5) over the road's bumps, and
# the loaders of the vehicle configuration and of scenario files.
# Pure: no IO in the per-cycle functions, no threads, no allocation per step.
add_library(teleop_vehicle
  src/noise_source.cpp
  src/vehicle_model.cpp
  src/motion_sensors.cpp
  src/ride_model.cpp
  src/road.cpp
  src/range_sensors.cpp
  src/vehicle_config.cpp
  src/scenario.cpp)
add_library(teleop::vehicle ALIAS teleop_vehicle)
target_compile_features(teleop_vehicle PUBLIC cxx_std_23)
target_include_directories(teleop_vehicle PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Both PUBLIC: the sensor and world headers take and return Eigen vectors, and the loaders
# throw teleop::ConfigError, which a caller catches.
target_link_libraries(teleop_vehicle PUBLIC Eigen3::Eigen teleop::core)
teleop_set_warnings(teleop_vehicle)
