add_library(teleop_kinematics
  src/hexapod.cpp
  src/home_pose.cpp
  src/inverse_kinematics.cpp
  src/forward_kinematics.cpp
  src/workspace.cpp)
add_library(teleop::kinematics ALIAS teleop_kinematics)
target_include_directories(teleop_kinematics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# teleop::core PUBLIC: the headers size their arrays with its kLegCount.
target_link_libraries(teleop_kinematics PUBLIC Eigen3::Eigen teleop::core)
teleop_set_warnings(teleop_kinematics)
