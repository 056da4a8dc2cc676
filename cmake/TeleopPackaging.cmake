# Debian packages with CPack (`deploy/package.sh` builds them for /usr and /etc):
#   teleop-common  teleop-spy, teleop-pki, the DDS profiles, the teleop user, the credentials
#                  folder, the discovery-server unit, the scenarios
#   teleop-master  the simulator host: teleop-master, teleop-estop, teleop-view, its unit and
#                  configuration
#   teleop-slave   the vehicle computer: teleop-slave, teleop-vehicle-sim, teleop-can-up, the
#                  DBC, its units and configuration
# What goes where is deploy/CMakeLists.txt's table. Files under the configuration folder are
# conffiles (teleop_install_conffiles), so dpkg keeps a site's edits. Library dependencies come
# from dpkg-shlibdeps; the tools the programs call are named here.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "teleop")
set(CPACK_PACKAGE_VENDOR "teleop")
set(CPACK_PACKAGE_CONTACT "teleop maintainers <teleop@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL common master slave)
set(CPACK_DEBIAN_FILE_NAME "DEB-DEFAULT")
set(CPACK_DEBIAN_PACKAGE_SECTION "misc")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE "gzip")
set(CPACK_STRIP_FILES ON)
# A package for /usr puts its configuration in /etc (absolute): CPack then installs through
# DESTDIR.
if(IS_ABSOLUTE "${CMAKE_INSTALL_SYSCONFDIR}")
  set(CPACK_SET_DESTDIR ON)
endif()
set(CPACK_PACKAGING_INSTALL_PREFIX "${CMAKE_INSTALL_PREFIX}")

set(CPACK_DEBIAN_COMMON_PACKAGE_NAME "teleop-common")
set(CPACK_DEBIAN_MASTER_PACKAGE_NAME "teleop-master")
set(CPACK_DEBIAN_SLAVE_PACKAGE_NAME "teleop-slave")
set(CPACK_COMPONENT_COMMON_DESCRIPTION
  "teleop: the DDS profiles, the spy, the site PKI tool and the service user")
set(CPACK_COMPONENT_MASTER_DESCRIPTION
  "teleop: the driving simulator's host (Stewart platform, operator input, cues)")
set(CPACK_COMPONENT_SLAVE_DESCRIPTION
  "teleop: the vehicle computer (actuators and sensors on CAN, the safety supervisor)")
set(common_depends "teleop-common (= ${PROJECT_VERSION})")
set(CPACK_DEBIAN_COMMON_PACKAGE_DEPENDS "openssl, systemd")
set(CPACK_DEBIAN_COMMON_PACKAGE_RECOMMENDS "fastdds-tools")
set(CPACK_DEBIAN_MASTER_PACKAGE_DEPENDS "${common_depends}")
set(CPACK_DEBIAN_MASTER_PACKAGE_RECOMMENDS "gnuplot-nox")
set(CPACK_DEBIAN_SLAVE_PACKAGE_DEPENDS "${common_depends}, iproute2")
set(CPACK_DEBIAN_SLAVE_PACKAGE_RECOMMENDS "can-utils, gnuplot-nox")

# conffiles and maintainer scripts, per package.
foreach(component common master slave)
  string(TOUPPER ${component} upper)
  set(dir "${PROJECT_BINARY_DIR}/package/${component}")
  get_property(conffiles GLOBAL PROPERTY TELEOP_CONFFILES_${component})
  list(JOIN conffiles "\n" conffiles_text)
  file(WRITE "${dir}/conffiles" "${conffiles_text}\n")
  if(component STREQUAL "common")
    set(postinst "${PROJECT_SOURCE_DIR}/deploy/package/common.postinst")
  else()
    set(postinst "${PROJECT_SOURCE_DIR}/deploy/package/units.postinst")
  endif()
  file(COPY_FILE "${postinst}" "${dir}/postinst")
  file(CHMOD "${dir}/postinst" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
    GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  set(CPACK_DEBIAN_${upper}_PACKAGE_CONTROL_EXTRA "${dir}/conffiles;${dir}/postinst")
endforeach()

include(CPack)
