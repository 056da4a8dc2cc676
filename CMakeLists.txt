cmake_minimum_required(VERSION 3.25)
project(teleop VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Teleoperation of an electric vehicle from a Stewart-platform driving simulator")

# Options: each one is a real build choice, not a feature switch in the code.
option(TELEOP_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(TELEOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TELEOP_BUILD_TESTS "Build the GoogleTest suites and register them with CTest" ON)
option(TELEOP_BUILD_BENCHMARKS "Build the Google Benchmark executables (never run by ctest)" ON)
option(TELEOP_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)

# The language level is each target's (target_compile_features: C++23, a few C++17 for
# third-party headers); no GNU extensions anywhere.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/TeleopWarnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
# DDS Security: the credentials are checked with OpenSSL before Fast DDS loads them.
find_package(OpenSSL REQUIRED)

# Where the binaries look for their default configuration and DDS profiles: the source tree
# when run from this build tree, the installed copy otherwise (common/core/src/default_paths.cpp).
# The configuration installs to <prefix>/<sysconfdir>/teleop (dds/ below it; deploy/CMakeLists.txt);
# an installed binary finds it relative to itself (TELEOP_BIN_TO_CONFIG_DIR), so that a tree
# installed with another --prefix or a DESTDIR reads its own copy, and else at the prefix
# configured here. A package for /usr sets CMAKE_INSTALL_SYSCONFDIR=/etc (absolute).
set(TELEOP_SOURCE_CONFIG_DIR "${PROJECT_SOURCE_DIR}/deploy/config")
set(TELEOP_SOURCE_DDS_DIR "${PROJECT_SOURCE_DIR}/deploy/dds")
set(TELEOP_CONFIG_INSTALL_DIR "${CMAKE_INSTALL_SYSCONFDIR}/teleop")
if(IS_ABSOLUTE "${CMAKE_INSTALL_SYSCONFDIR}")
  set(TELEOP_INSTALLED_CONFIG_DIR "${TELEOP_CONFIG_INSTALL_DIR}")
else()
  set(TELEOP_INSTALLED_CONFIG_DIR "${CMAKE_INSTALL_PREFIX}/${TELEOP_CONFIG_INSTALL_DIR}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_SYSCONFDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}")
  set(TELEOP_BIN_TO_CONFIG_DIR "")
else()
  file(RELATIVE_PATH TELEOP_BIN_TO_CONFIG_DIR "/prefix/${CMAKE_INSTALL_BINDIR}"
    "/prefix/${TELEOP_CONFIG_INSTALL_DIR}")
endif()

# The git revision every binary's --version names, read when the build tree is configured (a
# build from a release tarball has none); configuring again refreshes it.
execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" rev-parse --short=12 HEAD
  OUTPUT_VARIABLE TELEOP_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE git_result ERROR_QUIET)
if(NOT git_result EQUAL 0 OR TELEOP_GIT_REVISION STREQUAL "")
  set(TELEOP_GIT_REVISION "unknown")
endif()

if(TELEOP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

if(TELEOP_FUZZ)
  enable_testing()
  include(cmake/TeleopFuzz.cmake)
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(master)
add_subdirectory(slave)
add_subdirectory(spy)
# The deployment: configuration, DDS profiles, systemd units, the CAN bring-up script.
add_subdirectory(deploy)
include(cmake/TeleopPackaging.cmake)

if(TELEOP_BUILD_TESTS OR TELEOP_BUILD_BENCHMARKS)
  add_subdirectory(tests)
endif()
if(TELEOP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
