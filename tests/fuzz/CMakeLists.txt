# libFuzzer targets, one per input path (README.md). Built only by the fuzz preset
# (TELEOP_FUZZ, cmake/TeleopFuzz.cmake); `ctest --preset fuzz` runs each for a bounded time on
# its committed corpus, deploy/fuzz.sh for longer.

# How long each CTest run fuzzes (s); the committed corpus is replayed first, within it.
set(TELEOP_FUZZ_SECONDS 15 CACHE STRING "Seconds each CTest fuzz run lasts")

add_custom_target(teleop_fuzz_targets)

# teleop_add_fuzzer(NAME SOURCES a.cpp ... LIBS ...): a libFuzzer executable fuzz_NAME, its
# seed corpus corpus/NAME/, its dictionary NAME.dict when present, and a CTest run of it
# (label fuzz) that writes new inputs to the build tree, never to the committed corpus.
function(teleop_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_compile_features(${target} PRIVATE cxx_std_23)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  teleop_set_warnings(${target})
  add_dependencies(teleop_fuzz_targets ${target})

  set(seeds "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set(found "${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}")
  set(artifacts "${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}")
  file(MAKE_DIRECTORY "${found}" "${artifacts}")
  set(options -max_total_time=${TELEOP_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
              -print_final_stats=1 -artifact_prefix=${artifacts}/)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict")
    list(APPEND options -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  add_test(NAME fuzz.${name} COMMAND ${target} ${options} "${found}" "${seeds}")
  math(EXPR limit "${TELEOP_FUZZ_SECONDS} * 4 + 60")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${limit})
endfunction()

# The master's JSON Lines commands and the platform configuration they read (no DDS, no drive
# loop), with the path of the configuration the commands start from.
add_library(teleop_fuzz_master_commands INTERFACE)
add_library(teleop::fuzz_master_commands ALIAS teleop_fuzz_master_commands)
target_compile_features(teleop_fuzz_master_commands INTERFACE cxx_std_23)
target_link_libraries(teleop_fuzz_master_commands INTERFACE teleop::master_commands)
target_compile_definitions(teleop_fuzz_master_commands INTERFACE
  TELEOP_FUZZ_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")

teleop_add_fuzzer(ik SOURCES ik_fuzzer.cpp LIBS teleop::fuzz_master_commands)
teleop_add_fuzzer(fk SOURCES fk_fuzzer.cpp LIBS teleop::fuzz_master_commands)
teleop_add_fuzzer(dynamics SOURCES dynamics_fuzzer.cpp LIBS teleop::fuzz_master_commands)

teleop_add_fuzzer(platform_config SOURCES platform_config_fuzzer.cpp
  LIBS teleop::fuzz_master_commands)
teleop_add_fuzzer(slave_config SOURCES slave_config_fuzzer.cpp LIBS teleop::slave_lib teleop::core)
teleop_add_fuzzer(vehicle_config SOURCES vehicle_config_fuzzer.cpp LIBS teleop::vehicle)
teleop_add_fuzzer(scenario SOURCES scenario_fuzzer.cpp LIBS teleop::vehicle)
# The operator input from its own source (the master's hardware library would pull in
# CANopen and the simulated platform).
add_library(teleop_fuzz_operator_input STATIC
  ${PROJECT_SOURCE_DIR}/master/hw/src/operator_input_config.cpp
  ${PROJECT_SOURCE_DIR}/master/hw/src/operator_input_mapper.cpp
  ${PROJECT_SOURCE_DIR}/master/hw/src/operator_input.cpp)
target_include_directories(teleop_fuzz_operator_input PUBLIC ${PROJECT_SOURCE_DIR}/master/hw/include)
target_link_libraries(teleop_fuzz_operator_input PUBLIC teleop::core teleop::messages)
add_library(teleop::fuzz_operator_input ALIAS teleop_fuzz_operator_input)
target_compile_features(teleop_fuzz_operator_input PUBLIC cxx_std_23)
teleop_set_warnings(teleop_fuzz_operator_input)

teleop_add_fuzzer(operator_config SOURCES operator_config_fuzzer.cpp
  LIBS teleop::fuzz_operator_input)

teleop_add_fuzzer(dds_profiles SOURCES dds_profiles_fuzzer.cpp LIBS fastrtps)
# The wire conversions of the DDS adapter (teleop::dds_wire).
teleop_add_fuzzer(dds_samples SOURCES dds_samples_fuzzer.cpp
  LIBS teleop::dds teleop::dds_wire teleop::core)

teleop_add_fuzzer(can_protocol SOURCES can_protocol_fuzzer.cpp LIBS teleop::can teleop::core)
teleop_add_fuzzer(evdev_input SOURCES evdev_input_fuzzer.cpp LIBS teleop::fuzz_operator_input)

# The generated wire types are C++11 (fastddsgen). In C++20 mode clang 14 finds Fast CDR's
# endianness comparisons ambiguous with Fast DDS's templated enum operator==, which g++
# accepts; the generated sources are C++17 (idl/CMakeLists.txt), and here without the C++20
# concepts level that cmake/TeleopFuzz.cmake claims for std::expected.
target_compile_options(teleop_idl PRIVATE -U__cpp_concepts)
