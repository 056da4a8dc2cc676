teleop_add_gtest(cueing_tests
  SOURCES filters_test.cpp washout_test.cpp cue_sources_test.cpp ride_cue_test.cpp
  LIBS teleop::cueing)
# Its own binary: it replaces the global operator new to count allocations.
teleop_add_gtest(cueing_no_allocation_tests
  SOURCES no_allocation_test.cpp
  LIBS teleop::cueing teleop::test_allocation_counter)
