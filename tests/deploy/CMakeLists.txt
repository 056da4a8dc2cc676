# The deployment (deploy/): the CAN bring-up script against a fake ip, and `cmake --install`
# of this build tree into a DESTDIR. The script's real kernel path runs in tests/uml.
add_test(NAME deploy.can_up
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/can_up_test.sh ${PROJECT_SOURCE_DIR}/deploy/can/can-up.sh
    ${CMAKE_CURRENT_SOURCE_DIR}/fake_ip.sh)
# Needs the whole tree built (it installs it), as `ctest` after a full build has it.
add_test(NAME deploy.install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
    ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_SBINDIR}
    ${TELEOP_CONFIG_INSTALL_DIR} ${TELEOP_SYSTEMD_UNIT_DIR} ${TELEOP_SYSUSERS_DIR}
    ${CMAKE_INSTALL_DATADIR})
set_tests_properties(deploy.install PROPERTIES TIMEOUT 300)
# The site PKI tool (deploy/security/teleop-pki.sh), in a temporary folder.
add_test(NAME deploy.pki
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pki_test.sh ${PROJECT_SOURCE_DIR}/deploy/security/teleop-pki.sh)
set_tests_properties(deploy.pki PROPERTIES TIMEOUT 120)
# Every program's --help and --version.
add_test(NAME deploy.help_version
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/help_version_test.sh ${PROJECT_VERSION}
    ${TELEOP_GIT_REVISION} ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE:teleop-master> $<TARGET_FILE:teleop-slave> $<TARGET_FILE:teleop-spy>
    $<TARGET_FILE:teleop-view> $<TARGET_FILE:teleop-estop> $<TARGET_FILE:teleop-drive-emulator>
    $<TARGET_FILE:teleop-vehicle-sim> $<TARGET_FILE:teleop-can-dbc>)
# The Debian packages: built with CPack from this tree, their contents, conffiles and
# dependencies, and dpkg's install and upgrade into a scratch root.
add_test(NAME deploy.packages
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR}
    ${TELEOP_INSTALLED_CONFIG_DIR} ${PROJECT_VERSION})
set_tests_properties(deploy.packages PROPERTIES TIMEOUT 300)
# Every program's bad setup: one line "NAME: error: WHAT" on standard error and exit 2.
add_test(NAME deploy.setup_errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup_errors_test.sh ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE:teleop-master> $<TARGET_FILE:teleop-slave> $<TARGET_FILE:teleop-spy>
    $<TARGET_FILE:teleop-view> $<TARGET_FILE:teleop-estop> $<TARGET_FILE:teleop-drive-emulator>
    $<TARGET_FILE:teleop-vehicle-sim> $<TARGET_FILE:teleop-can-dbc>)
set_tests_properties(deploy.setup_errors PROPERTIES TIMEOUT 120)
# The mutation check's list still applies to the sources: each mutant's text occurs exactly
# once in its file (the check itself runs on purpose: deploy/mutants.sh).
add_test(NAME deploy.mutants_apply
  COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/mutants.sh --check)
set_tests_properties(deploy.mutants_apply PROPERTIES TIMEOUT 60)
