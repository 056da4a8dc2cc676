# Shared test support. An OBJECT library, so that its replaced operator new is always linked
# into the executables that use it (a static library's object would be skipped when nothing
# else in it is referenced first).
add_library(teleop_test_allocation_counter OBJECT allocation_counter.cpp)
add_library(teleop::test_allocation_counter ALIAS teleop_test_allocation_counter)
target_compile_features(teleop_test_allocation_counter PUBLIC cxx_std_23)
target_include_directories(teleop_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
teleop_set_warnings(teleop_test_allocation_counter)

# A per-test scratch folder (header-only).
add_library(teleop_test_scratch_dir INTERFACE)
add_library(teleop::test_scratch_dir ALIAS teleop_test_scratch_dir)
target_compile_features(teleop_test_scratch_dir INTERFACE cxx_std_23)
target_include_directories(teleop_test_scratch_dir INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# The thesis platform from its reference numbers, for tests of the math alone (header-only).
add_library(teleop_test_thesis_platform INTERFACE)
add_library(teleop::test_thesis_platform ALIAS teleop_test_thesis_platform)
target_compile_features(teleop_test_thesis_platform INTERFACE cxx_std_23)
target_include_directories(teleop_test_thesis_platform INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_test_thesis_platform INTERFACE teleop::kinematics)
