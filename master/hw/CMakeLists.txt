# The master's hardware: small interfaces (leg drives, potentiometers) and their simulated
# implementation. A CAN implementation will sit beside the simulation.
add_library(teleop_master_hw
  src/simulated_platform.cpp)
add_library(teleop::master_hw ALIAS teleop_master_hw)
target_include_directories(teleop_master_hw PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_master_hw PUBLIC teleop::kinematics teleop::dynamics)
teleop_set_warnings(teleop_master_hw)
