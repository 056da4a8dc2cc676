add_library(teleop_dynamics
  src/inverse_dynamics.cpp
  src/platform_model.cpp
  src/pose_rates.cpp)
add_library(teleop::dynamics ALIAS teleop_dynamics)
target_compile_features(teleop_dynamics PUBLIC cxx_std_23)
target_include_directories(teleop_dynamics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# The public headers use kinematics' types and core's standard gravity.
target_link_libraries(teleop_dynamics PUBLIC Eigen3::Eigen teleop::kinematics teleop::core)
teleop_set_warnings(teleop_dynamics)
