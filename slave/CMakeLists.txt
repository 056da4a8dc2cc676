# The slave: a library with everything but main() (so tests reach it). The executable and the
# hardware wiring come with the rest of issue 6.
add_library(teleop_slave_lib
  src/safety_supervisor.cpp)
add_library(teleop::slave_lib ALIAS teleop_slave_lib)
target_include_directories(teleop_slave_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_slave_lib PRIVATE teleop::core)
teleop_set_warnings(teleop_slave_lib)
