# The soak run (deploy/soak.sh) for three minutes: the whole system on the simulated plant with
# the looping scenario; no memory or descriptor growth after the first minute beyond the
# script's bounds, no gap in any stream. Label soak; alone on the host (it measures resources,
# not timing, but a parallel test's processes would share its DDS domain's shared memory).
# Longer soaks are run on purpose: deploy/soak.sh 60.
add_test(NAME soak.three_minutes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/three_minutes_test.sh ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR})
set_tests_properties(soak.three_minutes PROPERTIES TIMEOUT 300 LABELS soak RUN_SERIAL TRUE)
