# Tests of common/dds: every one uses the loopback profile and domains from the allocator
# (tests/support/dds_domain.hpp).

# For tests that start DDS processes (here, tests/master, tests/spy): the test programs' paths,
# the process helper, the domain allocator and this folder's sample messages.
add_library(teleop_test_dds_programs INTERFACE)
add_library(teleop::test_dds_programs ALIAS teleop_test_dds_programs)
target_compile_features(teleop_test_dds_programs INTERFACE cxx_std_23)
target_include_directories(teleop_test_dds_programs INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_test_dds_programs INTERFACE teleop::test_subprocess
  teleop::test_dds_domain)

add_executable(teleop_dds_test_publisher test_publisher.cpp)
target_link_libraries(teleop_dds_test_publisher PRIVATE teleop::dds)
teleop_set_warnings(teleop_dds_test_publisher)

teleop_add_gtest(dds_transit_age_test SOURCES transit_age_test.cpp LIBS teleop::dds)
teleop_add_gtest(dds_roundtrip_test SOURCES roundtrip_test.cpp LIBS teleop::dds teleop_test_dds_programs)

set(dds_test_definitions
  TELEOP_TEST_PUBLISHER="$<TARGET_FILE:teleop_dds_test_publisher>"
  TELEOP_SPY="$<TARGET_FILE:teleop-spy>"
  TELEOP_TEST_PROFILES="${CMAKE_CURRENT_SOURCE_DIR}/test_profiles.xml")
target_compile_definitions(teleop_test_dds_programs INTERFACE ${dds_test_definitions})

teleop_add_gtest(dds_events_test SOURCES events_test.cpp
  LIBS teleop::dds teleop_test_dds_programs fastrtps fastcdr)
add_dependencies(dds_events_test teleop_dds_test_publisher)
teleop_add_gtest(dds_profile_test SOURCES profile_test.cpp
  LIBS teleop::dds teleop::test_dds_domain fastrtps fastcdr teleop::test_scratch_dir)
teleop_add_gtest(dds_loopback_only_test SOURCES loopback_only_test.cpp
  LIBS teleop::dds teleop_test_dds_programs nlohmann_json::nlohmann_json)
add_dependencies(dds_loopback_only_test teleop_dds_test_publisher teleop-spy)
teleop_add_gtest(dds_health_publisher_test SOURCES health_publisher_test.cpp
  LIBS teleop::dds teleop_test_dds_programs)
# DDS Security: the credentials checks, with a site made by deploy/security/teleop-pki.sh.
teleop_add_gtest(dds_security_test SOURCES security_test.cpp
  LIBS teleop::dds teleop::test_dds_domain teleop::test_subprocess teleop::test_scratch_dir)
target_compile_definitions(dds_security_test PRIVATE
  TELEOP_PKI_TOOL="${PROJECT_SOURCE_DIR}/deploy/security/teleop-pki.sh")
# Field by field, the wire -> message checks (teleop::dds_wire's conversions, without DDS).
teleop_add_gtest(dds_wire_validation_test SOURCES wire_validation_test.cpp
  LIBS teleop::dds teleop::dds_wire)
teleop_add_gtest(dds_thread_priority_test SOURCES thread_priority_test.cpp
  LIBS teleop::dds teleop::test_dds_domain)
