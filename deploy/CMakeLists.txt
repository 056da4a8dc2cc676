# What `cmake --install` puts on a machine, in the FHS places under the prefix (relative
# destinations, so that --prefix and DESTDIR relocate all of it), and in which of the three
# Debian packages (cmake/TeleopPackaging.cmake) each part goes: teleop-common (C), teleop-master
# (M, the simulator host), teleop-slave (S, the vehicle computer):
#   bin/teleop-master, teleop-estop, teleop-view, teleop-drive-emulator           M
#   bin/teleop-slave, teleop-vehicle-sim, teleop-plot-vehicle (plot-vehicle.sh)   S
#   bin/teleop-spy                                                               C
#   sbin/teleop-can-up (deploy/can/can-up.sh)                                    S
#   sbin/teleop-pki (deploy/security/teleop-pki.sh, a site's DDS PKI)            C
#   <sysconfdir>/teleop/platform.yaml, hardware.yaml, potentiometers_iio.yaml,
#                       operator.yaml, master.env                                M
#   <sysconfdir>/teleop/slave.yaml, vehicle.yaml, slave.env                      S
#   <sysconfdir>/teleop/dds/teleop_profiles.xml                                  C
#   <sysconfdir>/teleop/security/  DDS Security credentials, one folder per identity
#                       (the site copies them in; 0750, never in the repo)       C
#   lib/systemd/system/teleop-master.service                                     M
#   lib/systemd/system/teleop-slave@.service, teleop-can@.service                S
#   lib/systemd/system/teleop-discovery-server.service                           C
#   lib/sysusers.d/teleop.conf (the teleop system user), lib/tmpfiles.d/teleop.conf
#                       (owner root:teleop and modes of security/)               C
#   share/teleop/scenarios/*.yaml                                                C
#   share/teleop/can/vehicle.dbc                                                 S
#   share/teleop/view/ (the live view's page)                                    M
# TELEOP_CONFIG_INSTALL_DIR and TELEOP_INSTALLED_CONFIG_DIR come from the top CMakeLists.txt.

set(TELEOP_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
  "systemd unit directory (relative: under the install prefix)")
set(TELEOP_SYSUSERS_DIR "lib/sysusers.d" CACHE STRING
  "systemd sysusers.d directory (relative: under the install prefix)")
set(TELEOP_TMPFILES_DIR "lib/tmpfiles.d" CACHE STRING
  "systemd tmpfiles.d directory (relative: under the install prefix)")

# teleop_install_conffiles(COMPONENT C DESTINATION DIR FILES F...): the configuration a site
# edits. Installed as plain files; in the Debian packages they are conffiles (the global
# property TELEOP_CONFFILES_<C> lists them for cmake/TeleopPackaging.cmake), so that dpkg keeps
# a site's edits on an upgrade. A bare `cmake --install` over an edited file replaces it.
function(teleop_install_conffiles)
  cmake_parse_arguments(ARG "" "COMPONENT;DESTINATION" "FILES" ${ARGN})
  install(FILES ${ARG_FILES} DESTINATION ${ARG_DESTINATION} COMPONENT ${ARG_COMPONENT})
  set(dir "${ARG_DESTINATION}")
  if(NOT IS_ABSOLUTE "${dir}")
    set(dir "${CMAKE_INSTALL_PREFIX}/${dir}")
  endif()
  foreach(file IN LISTS ARG_FILES)
    get_filename_component(name "${file}" NAME)
    set_property(GLOBAL APPEND PROPERTY TELEOP_CONFFILES_${ARG_COMPONENT} "${dir}/${name}")
  endforeach()
endfunction()

teleop_install_conffiles(COMPONENT master DESTINATION ${TELEOP_CONFIG_INSTALL_DIR}
  FILES config/platform.yaml config/hardware.yaml config/potentiometers_iio.yaml
    config/operator.yaml systemd/master.env)
teleop_install_conffiles(COMPONENT slave DESTINATION ${TELEOP_CONFIG_INSTALL_DIR}
  FILES config/slave.yaml config/vehicle.yaml systemd/slave.env)
teleop_install_conffiles(COMPONENT common DESTINATION ${TELEOP_CONFIG_INSTALL_DIR}/dds
  FILES dds/teleop_profiles.xml)

# teleop_install_script(SCRIPT NAME COMPONENT): installs a script of this folder as sbin/NAME, with its
# `version="source tree"` line naming this release, as the binaries' --version does.
function(teleop_install_script script name component)
  file(READ ${script} text)
  string(REPLACE "\nversion=\"source tree\"\n"
    "\nversion=\"${PROJECT_VERSION} (git ${TELEOP_GIT_REVISION})\"\n" released "${text}")
  if(released STREQUAL text)
    message(FATAL_ERROR "${script} has no version=\"source tree\" line")
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/scripts/${name} "${released}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
  install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/scripts/${name} DESTINATION ${CMAKE_INSTALL_SBINDIR}
    COMPONENT ${component})
endfunction()

# The units name absolute paths: the binaries, the script and the environment files where this
# configuration installs them.
set(TELEOP_UNIT_BIN_DIR "${CMAKE_INSTALL_FULL_BINDIR}")
set(TELEOP_UNIT_SBIN_DIR "${CMAKE_INSTALL_FULL_SBINDIR}")
set(TELEOP_UNIT_CONFIG_DIR "${TELEOP_INSTALLED_CONFIG_DIR}")
foreach(unit_and_component teleop-master.service:master teleop-slave@.service:slave
    teleop-can@.service:slave teleop-discovery-server.service:common)
  string(REPLACE ":" ";" pair "${unit_and_component}")
  list(GET pair 0 unit)
  list(GET pair 1 component)
  configure_file(systemd/${unit}.in ${CMAKE_CURRENT_BINARY_DIR}/systemd/${unit} @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/systemd/${unit} DESTINATION ${TELEOP_SYSTEMD_UNIT_DIR}
    COMPONENT ${component})
endforeach()
install(FILES systemd/teleop.sysusers DESTINATION ${TELEOP_SYSUSERS_DIR} RENAME teleop.conf
  COMPONENT common)
configure_file(systemd/teleop.tmpfiles.in ${CMAKE_CURRENT_BINARY_DIR}/systemd/teleop.tmpfiles @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/systemd/teleop.tmpfiles DESTINATION ${TELEOP_TMPFILES_DIR}
  RENAME teleop.conf COMPONENT common)

# The credentials folder: empty (keys never come from the source tree), readable by its owner
# and group only; the tmpfiles entry above gives it to root:teleop.
install(DIRECTORY DESTINATION ${TELEOP_CONFIG_INSTALL_DIR}/security
  DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
  COMPONENT common)
teleop_install_script(security/teleop-pki.sh teleop-pki common)

teleop_install_script(can/can-up.sh teleop-can-up slave)

install(FILES scenarios/demo.yaml scenarios/slave_drive.yaml
  DESTINATION ${CMAKE_INSTALL_DATADIR}/teleop/scenarios COMPONENT common)
install(FILES can/vehicle.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/teleop/can COMPONENT slave)
# The vehicle plots of a slave log (the docs name it).
install(PROGRAMS plot-vehicle.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME teleop-plot-vehicle
  COMPONENT slave)
