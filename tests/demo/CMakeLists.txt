# The demo's drive (deploy/demo-drive.sh, step 3 of deploy/demo.sh) as a test: slave, master and
# spy over loopback DDS through the shipped demo scenario; the run folder's summaries exist and
# parse, the plots are there. About 45 s (the scenario's 25 s plus the master's homing and
# parking). Needs the three binaries, jq and gnuplot.
add_test(NAME demo.drive
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/demo_drive_test.sh ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR})
set_tests_properties(demo.drive PROPERTIES TIMEOUT 150)
