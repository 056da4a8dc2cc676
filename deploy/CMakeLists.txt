# What `cmake --install` puts on a machine, in the FHS places under the prefix (relative
# destinations, so that --prefix and DESTDIR relocate all of it):
#   bin/teleop-master, teleop-slave, teleop-spy, teleop-vehicle-sim, teleop-estop
#                                             (their own CMakeLists)
#   sbin/teleop-can-up                        deploy/can/can-up.sh
#   sbin/teleop-pki                           deploy/security/teleop-pki.sh (a site's DDS PKI)
#   <sysconfdir>/teleop/*.yaml, *.env         configuration; dds/teleop_profiles.xml
#   <sysconfdir>/teleop/security/             DDS Security credentials, one folder per identity
#                                             (the site copies them in; 0750, never in the repo)
#   lib/systemd/system/teleop-master.service, teleop-slave@.service, teleop-can@.service,
#                      teleop-discovery-server.service
#   lib/sysusers.d/teleop.conf                the teleop system user
#   lib/tmpfiles.d/teleop.conf                owner root:teleop and modes of security/
#   share/teleop/scenarios/*.yaml, can/vehicle.dbc
# TELEOP_CONFIG_INSTALL_DIR and TELEOP_INSTALLED_CONFIG_DIR come from the top CMakeLists.txt.

set(TELEOP_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
  "systemd unit directory (relative: under the install prefix)")
set(TELEOP_SYSUSERS_DIR "lib/sysusers.d" CACHE STRING
  "systemd sysusers.d directory (relative: under the install prefix)")
set(TELEOP_TMPFILES_DIR "lib/tmpfiles.d" CACHE STRING
  "systemd tmpfiles.d directory (relative: under the install prefix)")

# teleop_install_config(FILE [RENAME NAME] DESTINATION DIR): installs a configuration file the
# site edits. When DIR already holds a different file of that name (the site's edits), it is
# kept and the new one goes beside it as NAME.new, as dpkg does with changed conffiles.
function(teleop_install_config file)
  cmake_parse_arguments(ARG "" "RENAME;DESTINATION" "" ${ARGN})
  get_filename_component(name "${file}" NAME)
  if(ARG_RENAME)
    set(name "${ARG_RENAME}")
  endif()
  get_filename_component(source "${file}" ABSOLUTE)
  install(CODE "
    set(dir \"${ARG_DESTINATION}\")
    if(NOT IS_ABSOLUTE \"\${dir}\")
      set(dir \"\${CMAKE_INSTALL_PREFIX}/\${dir}\")
    endif()
    set(installed \"\$ENV{DESTDIR}\${dir}/${name}\")
    set(rename \"${name}\")
    if(EXISTS \"\${installed}\")
      execute_process(COMMAND \"${CMAKE_COMMAND}\" -E compare_files \"${source}\" \"\${installed}\"
        RESULT_VARIABLE differs)
      if(differs)
        set(rename \"${name}.new\")
        message(STATUS \"Keeping the edited \${installed}; the new one is ${name}.new\")
      endif()
    endif()
    file(INSTALL DESTINATION \"\${dir}\" TYPE FILE RENAME \"\${rename}\" FILES \"${source}\")
  ")
endfunction()

# teleop_install_script(SCRIPT NAME): installs a script of this folder as sbin/NAME, with its
# `version="source tree"` line naming this release, as the binaries' --version does.
function(teleop_install_script script name)
  file(READ ${script} text)
  string(REPLACE "\nversion=\"source tree\"\n"
    "\nversion=\"${PROJECT_VERSION} (git ${TELEOP_GIT_REVISION})\"\n" released "${text}")
  if(released STREQUAL text)
    message(FATAL_ERROR "${script} has no version=\"source tree\" line")
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/scripts/${name} "${released}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
  install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/scripts/${name} DESTINATION ${CMAKE_INSTALL_SBINDIR})
endfunction()

foreach(file platform.yaml hardware.yaml potentiometers_iio.yaml slave.yaml vehicle.yaml
    operator.yaml)
  teleop_install_config(config/${file} DESTINATION ${TELEOP_CONFIG_INSTALL_DIR})
endforeach()
teleop_install_config(dds/teleop_profiles.xml DESTINATION ${TELEOP_CONFIG_INSTALL_DIR}/dds)
teleop_install_config(systemd/master.env DESTINATION ${TELEOP_CONFIG_INSTALL_DIR})
teleop_install_config(systemd/slave.env DESTINATION ${TELEOP_CONFIG_INSTALL_DIR})

# The units name absolute paths: the binaries, the script and the environment files where this
# configuration installs them.
set(TELEOP_UNIT_BIN_DIR "${CMAKE_INSTALL_FULL_BINDIR}")
set(TELEOP_UNIT_SBIN_DIR "${CMAKE_INSTALL_FULL_SBINDIR}")
set(TELEOP_UNIT_CONFIG_DIR "${TELEOP_INSTALLED_CONFIG_DIR}")
foreach(unit teleop-master.service teleop-slave@.service teleop-can@.service
    teleop-discovery-server.service)
  configure_file(systemd/${unit}.in ${CMAKE_CURRENT_BINARY_DIR}/systemd/${unit} @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/systemd/${unit} DESTINATION ${TELEOP_SYSTEMD_UNIT_DIR})
endforeach()
install(FILES systemd/teleop.sysusers DESTINATION ${TELEOP_SYSUSERS_DIR} RENAME teleop.conf)
configure_file(systemd/teleop.tmpfiles.in ${CMAKE_CURRENT_BINARY_DIR}/systemd/teleop.tmpfiles @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/systemd/teleop.tmpfiles DESTINATION ${TELEOP_TMPFILES_DIR}
  RENAME teleop.conf)

# The credentials folder: empty (keys never come from the source tree), readable by its owner
# and group only; the tmpfiles entry above gives it to root:teleop.
install(DIRECTORY DESTINATION ${TELEOP_CONFIG_INSTALL_DIR}/security
  DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE)
teleop_install_script(security/teleop-pki.sh teleop-pki)

teleop_install_script(can/can-up.sh teleop-can-up)

install(FILES scenarios/demo.yaml scenarios/slave_drive.yaml
  DESTINATION ${CMAKE_INSTALL_DATADIR}/teleop/scenarios)
install(FILES can/vehicle.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/teleop/can)
