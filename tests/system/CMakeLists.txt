# The whole system as separate processes: teleop-master drive (the scripted operator, its
# simulated platform following the cues) and teleop-slave (its simulated vehicle), over DDS:
# on loopback, and across two network namespaces ("hosts") with loss, a cut link and a
# discovery server; through tc netem in user-mode Linux. Bash scripts on the real binaries.
# Label "system".
set(TELEOP_SYSTEM_SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/drive_rearm.yaml)
set(TELEOP_SYSTEM_BINARIES $<TARGET_FILE:teleop-master> $<TARGET_FILE:teleop-slave>)

# teleop_add_system_test(NAME SCRIPT TIMEOUT [MODE]): one script; it reserves its DDS domain
# itself (lib.sh, tests/support/dds_domains.sh).
function(teleop_add_system_test name script timeout)
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN} ${TELEOP_SYSTEM_BINARIES}
      ${TELEOP_SYSTEM_SCENARIO})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77
    LABELS system)
endfunction()

teleop_add_system_test(system.kill_master kill_master_test.sh 90)
teleop_add_system_test(system.kill_slave kill_slave_test.sh 90)
teleop_add_system_test(system.operator_unplug operator_unplug_test.sh 90)
teleop_add_system_test(system.two_hosts_loss two_hosts_test.sh 120 loss)
teleop_add_system_test(system.two_hosts_cut two_hosts_test.sh 150 cut)
teleop_add_system_test(system.two_hosts_discovery two_hosts_test.sh 120 discovery)
# 30 ms delay and 10 % loss each way through tc netem in a user-mode Linux guest that bridges
# the two hosts (this machine's kernel has no netem); skipped where linux.uml is missing.
teleop_add_system_test(system.two_hosts_netem two_hosts_test.sh 180 netem)
set_tests_properties(system.two_hosts_netem PROPERTIES LABELS "system;uml")
# DDS Security across the two hosts: the wire shows no plain text of the unsecured run; no
# intruder (no credentials, another CA, the spy's identity, another vehicle's simulator)
# moves a vehicle.
teleop_add_system_test(system.security_wire security_test.sh 150 wire)
teleop_add_system_test(system.security_intruders security_test.sh 240 intruders)
set_tests_properties(system.security_wire system.security_intruders PROPERTIES
  LABELS "system;security" ENVIRONMENT "TELEOP_SPY=$<TARGET_FILE:teleop-spy>")

# The vehicle obeys only its operator: a participant that no one authorised writes on the
# slave's domain (hostile_writer.cpp); each case asserts what the vehicle did.
add_executable(teleop_test_hostile_writer hostile_writer.cpp)
target_link_libraries(teleop_test_hostile_writer PRIVATE teleop::dds)
teleop_set_warnings(teleop_test_hostile_writer)
foreach(case alone takeover max_sequence bad_values estop_nan estop_stale estop_foreign
        sigstop_slave sigstop_master clock_ahead clock_behind)
  teleop_add_system_test(system.hostile.${case} hostile_test.sh 120 ${case})
  set_tests_properties(system.hostile.${case} PROPERTIES
    ENVIRONMENT "TELEOP_HOSTILE=$<TARGET_FILE:teleop_test_hostile_writer>"
    LABELS "system;hostile")
endforeach()

# The emergency stop across processes: the master's, a station's (teleop-estop), a slave that
# starts under an engaged stop, and the master's verdict on a stalled slave.
foreach(case master station late_slave stall two_stations)
  add_test(NAME system.estop_${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/estop_test.sh ${case} $<TARGET_FILE:teleop-master>
      $<TARGET_FILE:teleop-slave> $<TARGET_FILE:teleop-estop> ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(system.estop_${case} PROPERTIES TIMEOUT 150 SKIP_RETURN_CODE 77
    LABELS system)
endforeach()

# The demo drive while CPU hogs keep both cores busy and the spy echoes every topic: no stop
# but the scenario's own, no fault. Two drives, label "load", run on purpose (`ctest -L load`,
# more with `--repeat until-fail:5`), not by deploy/test.sh: one loaded drive in eight still
# ends in a false link-loss stop.
foreach(run 1 2)
  add_test(NAME load.demo_drive_${run}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/load_test.sh ${TELEOP_SYSTEM_BINARIES}
      ${PROJECT_SOURCE_DIR}/deploy/scenarios/demo.yaml)
  set_tests_properties(load.demo_drive_${run} PROPERTIES TIMEOUT 180 LABELS "system;load"
    RUN_SERIAL TRUE ENVIRONMENT "TELEOP_SPY=$<TARGET_FILE:teleop-spy>")
endforeach()

# Every output of every binary against /dev/full and a 64 KiB tmpfs in a private mount
# namespace: the message names the file, the exit status is the documented one.
add_test(NAME system.outputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs_test.sh $<TARGET_FILE:teleop-master>
    $<TARGET_FILE:teleop-slave> $<TARGET_FILE:teleop-spy> $<TARGET_FILE:teleop-can-dbc>
    ${PROJECT_SOURCE_DIR})
set_tests_properties(system.outputs PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
  LABELS "system;hostile")
