add_library(teleop_core
  src/config_reader.cpp
  src/default_paths.cpp
  src/fresh_path.cpp
  src/output_file.cpp
  src/wall_clock.cpp
  src/demand.cpp
  src/periodic_loop.cpp
  src/quantile.cpp
  src/version.cpp
  src/wakeup.cpp
  src/realtime_priority.cpp
  src/run_until.cpp
  src/setup_error.cpp)
add_library(teleop::core ALIAS teleop_core)
target_compile_features(teleop_core PUBLIC cxx_std_23)
target_include_directories(teleop_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_core PUBLIC Threads::Threads PRIVATE yaml-cpp)
target_compile_definitions(teleop_core PRIVATE
  TELEOP_SOURCE_CONFIG_DIR="${TELEOP_SOURCE_CONFIG_DIR}"
  TELEOP_INSTALLED_CONFIG_DIR="${TELEOP_INSTALLED_CONFIG_DIR}"
  TELEOP_BIN_TO_CONFIG_DIR="${TELEOP_BIN_TO_CONFIG_DIR}"
  TELEOP_BUILD_DIR="${PROJECT_BINARY_DIR}")
# TELEOP_GIT_REVISION comes from the top CMakeLists.txt.
set_source_files_properties(src/version.cpp PROPERTIES COMPILE_DEFINITIONS
  "TELEOP_PROJECT_VERSION=\"${PROJECT_VERSION}\";TELEOP_GIT_REVISION=\"${TELEOP_GIT_REVISION}\"")
teleop_set_warnings(teleop_core)
