# Tests that need a Linux kernel with SocketCAN: run inside user-mode Linux by run-in-uml.sh,
# which boots Debian's linux.uml on the host filesystem (about 4 s on an idle machine). Each is
# skipped (exit 77, with the reason) only where linux.uml is not installed or in a sanitizer
# build; deploy/debian-packages.txt lists user-mode-linux, so CI runs them. Label "uml".
set(TELEOP_RUN_IN_UML ${CMAKE_CURRENT_SOURCE_DIR}/run-in-uml.sh)

# AddressSanitizer cannot run inside user-mode Linux (its shadow memory collides with the
# guest's address space and it aborts), so a sanitizer build skips the tests that run our
# binaries there, saying why.
set(TELEOP_UML_SANITIZER_SKIP bash -c
  "echo 'SKIP: sanitizer build: AddressSanitizer cannot run inside user-mode Linux' && exit 77")

# teleop_add_uml_test(NAME [VCAN n] [TIMEOUT s] COMMAND cmd args...): registers `cmd` to run
# inside user-mode Linux with n vcan interfaces (default 1), bounded by s seconds (default 120).
function(teleop_add_uml_test name)
  cmake_parse_arguments(ARG "" "VCAN;TIMEOUT" "COMMAND" ${ARGN})
  if(NOT ARG_VCAN)
    set(ARG_VCAN 1)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  if(TELEOP_SANITIZE)
    add_test(NAME ${name} COMMAND ${TELEOP_UML_SANITIZER_SKIP})
  else()
    add_test(NAME ${name}
      COMMAND bash ${TELEOP_RUN_IN_UML} --vcan ${ARG_VCAN} --timeout ${ARG_TIMEOUT} --
        ${ARG_COMMAND}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  math(EXPR ctest_timeout "${ARG_TIMEOUT} + 30")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${ctest_timeout}
    LABELS uml)
endfunction()

add_test(NAME uml.harness_selftest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/harness_selftest.sh ${TELEOP_RUN_IN_UML})
set_tests_properties(uml.harness_selftest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 150 LABELS uml)

# SocketCanPort against the kernel: vcan0 and vcan1.
teleop_add_uml_test(uml.can_socketcan VCAN 2
  COMMAND $<TARGET_FILE:can_socketcan_tests> --gtest_brief=1)

# SocketCanPort beside can-utils (cansend, candump).
add_executable(can_port_probe can_port_probe.cpp)
target_link_libraries(can_port_probe PRIVATE teleop::can)
teleop_set_warnings(can_port_probe)
teleop_add_uml_test(uml.can_utils
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can_utils_test.sh $<TARGET_FILE:can_port_probe>)

# CandumpLogLine against candump's own lines for the same frames (teleop-slave --can-log).
teleop_add_uml_test(uml.candump_log
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/candump_log_test.sh $<TARGET_FILE:can_port_probe>)

# The committed DBC read by independent tools (python3-can for candump's log, python3-canmatrix
# for the DBC) gives the same signal values as our codec.
add_executable(can_dbc_crosscheck_sender can_dbc_crosscheck_sender.cpp)
target_link_libraries(can_dbc_crosscheck_sender PRIVATE teleop::can)
teleop_set_warnings(can_dbc_crosscheck_sender)
if(TELEOP_SANITIZE)
  add_test(NAME uml.can_dbc_crosscheck COMMAND ${TELEOP_UML_SANITIZER_SKIP})
else()
  add_test(NAME uml.can_dbc_crosscheck
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dbc_crosscheck_test.sh
      $<TARGET_FILE:can_dbc_crosscheck_sender> ${PROJECT_SOURCE_DIR}/deploy/can/vehicle.dbc)
endif()
set_tests_properties(uml.can_dbc_crosscheck PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180
  LABELS uml)

# teleop-slave and teleop-vehicle-sim as two processes on vcan0: the slave_drive scenario (an
# obstacle stop), a link-loss stop, and cansend's corrupt and replayed frames -> fault stops;
# then, on the host, the DBC cross-check of candump's recording against the slave's CSV.
if(TELEOP_SANITIZE)
  add_test(NAME uml.slave_vehicle COMMAND ${TELEOP_UML_SANITIZER_SKIP})
else()
  add_test(NAME uml.slave_vehicle
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slave_vehicle_crosscheck_test.sh
      $<TARGET_FILE:teleop-slave> $<TARGET_FILE:teleop-vehicle-sim>
      ${PROJECT_SOURCE_DIR}/deploy/scenarios/slave_drive.yaml
      ${PROJECT_SOURCE_DIR}/deploy/config/slave.yaml ${PROJECT_SOURCE_DIR}/deploy/can/vehicle.dbc
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
set_tests_properties(uml.slave_vehicle PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 360 LABELS uml)

# deploy/can/can-up.sh with the real kernel and ip (vcan; the bitrate path is tested with a
# fake ip in tests/deploy), then teleop-slave as a real vehicle runs it (--can --dds, no
# scenario) until SIGTERM, and as an unprivileged user with its unit's real-time limits. Its DDS
# participant is on the guest's own loopback, on a fixed domain (210): the guest has its own
# kernel and network, so no test on the host shares it and it needs no domain from the
# allocator (tests/support/dds_domain.hpp).
teleop_add_uml_test(uml.can_up TIMEOUT 180
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can_up_test.sh ${PROJECT_SOURCE_DIR}/deploy/can/can-up.sh
    $<TARGET_FILE:teleop-slave> 210 ${PROJECT_SOURCE_DIR}/deploy/systemd/teleop-slave@.service.in)

# The IIO potentiometers against six real kernel ADCs: i2c-stub chips read by the ti-adc081c
# driver, their values set with i2cset (i2c-tools); forward kinematics from what IIO reads
# gives the set leg lengths within one ADC step; a rail, a removed device and an unreadable
# scale are the named faults.
add_executable(iio_potentiometers_probe iio_potentiometers_probe.cpp)
target_link_libraries(iio_potentiometers_probe PRIVATE teleop::master_lib)
teleop_set_warnings(iio_potentiometers_probe)
teleop_add_uml_test(uml.iio_potentiometers TIMEOUT 300
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/iio_potentiometers_test.sh
    $<TARGET_FILE:iio_potentiometers_probe>
    ${PROJECT_SOURCE_DIR}/deploy/config/potentiometers_iio.yaml
    ${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml)

# teleop-master run on the CANopen drives and teleop-drive-emulator as two processes on vcan0:
# the circle's tracking, the standard frames in a candump capture, each injected drive fault,
# a killed emulator, and the start-up errors of a wrong node id and an SDO abort.
teleop_add_uml_test(uml.canopen_run TIMEOUT 900
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/canopen_run_test.sh $<TARGET_FILE:teleop-master>
    $<TARGET_FILE:teleop-drive-emulator> ${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml
    ${PROJECT_SOURCE_DIR}/deploy/config/hardware.yaml)

# teleop-slave --can-log replayed with canplayer onto vcan0: the same frames, and the values
# the slave decoded found on the replayed bus through the DBC.
if(TELEOP_SANITIZE)
  add_test(NAME uml.can_log_replay COMMAND ${TELEOP_UML_SANITIZER_SKIP})
else()
  add_test(NAME uml.can_log_replay
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can_log_replay_test.sh $<TARGET_FILE:teleop-slave>
      ${PROJECT_SOURCE_DIR}/deploy/scenarios/slave_drive.yaml
      ${PROJECT_SOURCE_DIR}/deploy/can/vehicle.dbc)
endif()
set_tests_properties(uml.can_log_replay PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS uml)

# The slave's CAN inputs on vcan0 beside teleop-vehicle-sim: a cangen flood of random ids and
# injected error frames (counted by id and class, bus-off a fault stop), then candump's capture
# of the wheel speeds replayed with canplayer (no replayed data taken, an E2E fault stop).
teleop_add_uml_test(uml.can_inputs TIMEOUT 150
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can_inputs_test.sh $<TARGET_FILE:teleop-slave>
    $<TARGET_FILE:teleop-vehicle-sim> ${PROJECT_SOURCE_DIR}/deploy/scenarios/slave_drive.yaml
    ${PROJECT_SOURCE_DIR}/deploy/config/slave.yaml)
# teleop-slave over DDS on vcan0 beside teleop-vehicle-sim: each IMU frame wakes the loop (its
# vehicle state leaves with the frame, not at the next cycle); the latency with and without the
# watch is printed. Its DDS participant is on the guest's own loopback (domain 210).
teleop_add_uml_test(uml.imu_watch TIMEOUT 180
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/imu_watch_test.sh $<TARGET_FILE:teleop-slave>
    $<TARGET_FILE:teleop-vehicle-sim> ${PROJECT_SOURCE_DIR}/deploy/scenarios/slave_drive.yaml 210)
# A guest is one slow virtual CPU: with another test beside it on this host its processes
# stall for hundreds of milliseconds (a vehicle at 4 m/s then stops a metre late). Each UML
# test runs alone.
get_property(teleop_uml_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${teleop_uml_tests} PROPERTIES RUN_SERIAL TRUE)
