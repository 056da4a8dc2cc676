teleop_add_gtest(core_tests SOURCES config_reader_test.cpp latest_value_test.cpp periodic_loop_test.cpp
  LIBS teleop::core)
