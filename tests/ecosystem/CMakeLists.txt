# The ecosystem check: a recording of a short run, read with the libraries Foxglove uses
# (@mcap/core, @mcap/support, @foxglove/omgidl-*), pinned in package-lock.json and installed
# by deploy/test.sh (npm ci).
find_program(NODE_EXECUTABLE node REQUIRED)

set(run_dir "${CMAKE_CURRENT_BINARY_DIR}/run")
add_test(NAME ecosystem_mcap_recording
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/record_fixture.sh" $<TARGET_FILE:teleop-spy>
          $<TARGET_FILE:teleop_dds_test_publisher> "${run_dir}")
set_tests_properties(ecosystem_mcap_recording PROPERTIES
  FIXTURES_SETUP ecosystem_recording TIMEOUT 120)

add_test(NAME ecosystem_mcap_foxglove
  COMMAND "${NODE_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.mjs" "${run_dir}")
set_tests_properties(ecosystem_mcap_foxglove PROPERTIES
  FIXTURES_REQUIRED ecosystem_recording TIMEOUT 120)

# The check can fail: a recording with one byte changed is refused.
add_test(NAME ecosystem_mcap_foxglove_refuses_damage
  COMMAND "${NODE_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.mjs" "${run_dir}-damaged")
set_tests_properties(ecosystem_mcap_foxglove_refuses_damage PROPERTIES
  FIXTURES_REQUIRED ecosystem_recording TIMEOUT 120 WILL_FAIL TRUE)

# Label ecosystem: ctest -L ecosystem (docs/testing.md).
set_tests_properties(ecosystem_mcap_recording ecosystem_mcap_foxglove
  ecosystem_mcap_foxglove_refuses_damage PROPERTIES LABELS ecosystem)
