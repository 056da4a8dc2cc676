# Tests of teleop-spy: the spy and a publisher process, loopback profile, own domain ids.
teleop_add_gtest(spy_test SOURCES spy_test.cpp
  LIBS teleop::dds teleop_test_dds_programs nlohmann_json::nlohmann_json)
add_dependencies(spy_test teleop-spy teleop_dds_test_publisher)

teleop_add_gtest(spy_stream_stats_test SOURCES stream_stats_test.cpp LIBS teleop::spy_lib)

teleop_add_gtest(spy_record_replay_test SOURCES record_replay_test.cpp
  LIBS teleop::mcap teleop_test_dds_programs teleop::test_scratch_dir)
add_dependencies(spy_record_replay_test teleop-spy teleop_dds_test_publisher)
teleop_add_gtest(spy_recording_test SOURCES recording_test.cpp
  LIBS teleop::spy_lib teleop::mcap teleop::idl teleop::test_scratch_dir)

add_test(NAME spy.replay_drives_master
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/replay_drives_master_test.sh" "${PROJECT_BINARY_DIR}"
          "${PROJECT_SOURCE_DIR}/deploy/scenarios/demo.yaml"
          "${CMAKE_CURRENT_BINARY_DIR}/replay_drives_master")
set_tests_properties(spy.replay_drives_master PROPERTIES TIMEOUT 180)

add_subdirectory(view)
