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

# The ConfigError of a load, and what every configuration loader promises of it (header-only).
add_library(teleop_test_config_error INTERFACE)
add_library(teleop::test_config_error ALIAS teleop_test_config_error)
target_include_directories(teleop_test_config_error INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_test_config_error INTERFACE teleop::core)

# The thesis platform from its reference numbers, for tests of the math alone (header-only).
add_library(teleop_test_thesis_platform INTERFACE)
add_library(teleop::test_thesis_platform ALIAS teleop_test_thesis_platform)
target_compile_features(teleop_test_thesis_platform INTERFACE cxx_std_23)
target_include_directories(teleop_test_thesis_platform INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_test_thesis_platform INTERFACE teleop::kinematics)

# A child process for tests: the one way a test starts a process (header-only).
add_library(teleop_test_subprocess INTERFACE)
add_library(teleop::test_subprocess ALIAS teleop_test_subprocess)
target_include_directories(teleop_test_subprocess INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_test_subprocess INTERFACE teleop::core)

# DDS domains reserved at run time, so that tests running side by side never share one;
# dds_domains.sh is the same allocator for shell tests.
add_library(teleop_test_dds_domain STATIC dds_domain.cpp)
add_library(teleop::test_dds_domain ALIAS teleop_test_dds_domain)
target_include_directories(teleop_test_dds_domain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
teleop_set_warnings(teleop_test_dds_domain)

if(TELEOP_BUILD_TESTS)
  # The allocator itself: distinct ids in one process and across a child, the pool's end, and
  # the shell helper's pool equal to this one.
  teleop_add_gtest(test_support_dds_domain_test SOURCES dds_domain_test.cpp
    LIBS teleop::test_dds_domain teleop::test_subprocess teleop::test_scratch_dir)
  target_compile_definitions(test_support_dds_domain_test PRIVATE
    TELEOP_DDS_DOMAINS_SH="${CMAKE_CURRENT_SOURCE_DIR}/dds_domains.sh")
  teleop_add_gtest(support_tests SOURCES allocation_counter_test.cpp
    LIBS teleop::test_allocation_counter)
endif()

# Decoding a frame of a node whose epoch a test does not know.
add_library(teleop_test_can_decode INTERFACE)
add_library(teleop::test_can_decode ALIAS teleop_test_can_decode)
target_include_directories(teleop_test_can_decode INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_test_can_decode INTERFACE teleop::can)
