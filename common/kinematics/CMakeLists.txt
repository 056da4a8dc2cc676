add_library(teleop_kinematics
  src/hexapod.cpp
  src/home_pose.cpp
  src/inverse_kinematics.cpp
  src/forward_kinematics.cpp
  src/workspace.cpp)
add_library(teleop::kinematics ALIAS teleop_kinematics)
target_compile_features(teleop_kinematics PUBLIC cxx_std_23)
target_include_directories(teleop_kinematics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# teleop::core PUBLIC: the headers size their arrays with its kLegCount.
target_link_libraries(teleop_kinematics PUBLIC Eigen3::Eigen teleop::core)
teleop_set_warnings(teleop_kinematics)
# The 1 kHz loop's hot path: -O3 unrolls the fixed-size Newton elimination, and without errno
# (never read here) sqrt is one instruction. Debug builds stay unoptimised.
target_compile_options(teleop_kinematics PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3> -fno-math-errno)
