teleop_add_gtest(core_tests SOURCES config_reader_test.cpp default_paths_test.cpp latest_value_test.cpp periodic_loop_test.cpp
  unique_fd_test.cpp fresh_path_test.cpp realtime_priority_test.cpp run_until_test.cpp
  output_file_test.cpp quantile_test.cpp setup_error_test.cpp
  LIBS teleop::core teleop::test_scratch_dir teleop::test_config_error)
target_compile_definitions(core_tests PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
