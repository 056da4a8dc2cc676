# Shared test support. An OBJECT library, so that its replaced operator new is always linked
# into the executables that use it (a static library's object would be skipped when nothing
# else in it is referenced first).
add_library(teleop_test_allocation_counter OBJECT allocation_counter.cpp)
add_library(teleop::test_allocation_counter ALIAS teleop_test_allocation_counter)
target_include_directories(teleop_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
teleop_set_warnings(teleop_test_allocation_counter)
