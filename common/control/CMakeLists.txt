# Pure control laws: the PID of the leg and actuator loops and the pose-setpoint motion
# limiter. No IO, no threads, no allocation in the per-cycle functions.
add_library(teleop_control
  src/motion_limiter.cpp
  src/pid.cpp)
add_library(teleop::control ALIAS teleop_control)
target_compile_features(teleop_control PUBLIC cxx_std_23)
target_include_directories(teleop_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Eigen and kinematics are PUBLIC: motion_limiter.hpp takes and returns kinematics::PoseVector.
target_link_libraries(teleop_control PUBLIC Eigen3::Eigen teleop::kinematics PRIVATE teleop::core)
teleop_set_warnings(teleop_control)
