# Motion cueing: the classical washout (vehicle motion -> platform pose within Table 2), its
# discrete filters, and the cue sources (IMU, kinematic vehicle, the ride model with the thesis'
# bump, whose model lives in common/vehicle: the simulated vehicle's IMU uses it too).
# Pure: no IO, no threads, no allocation in the per-cycle functions.
add_library(teleop_cueing
  src/cue_sources.cpp
  src/filters.cpp
  src/ride_cue.cpp
  src/washout.cpp)
add_library(teleop::cueing ALIAS teleop_cueing)
target_compile_features(teleop_cueing PUBLIC cxx_std_23)
target_include_directories(teleop_cueing PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# control and core are PUBLIC: washout.hpp holds a control::MotionLimiterConfig and uses
# core's units for its defaults; Eigen comes with control and is used in every header;
# vehicle for ride_cue.hpp, which takes the ride model's motion.
target_link_libraries(teleop_cueing PUBLIC teleop::control teleop::core teleop::vehicle
  Eigen3::Eigen)
teleop_set_warnings(teleop_cueing)
