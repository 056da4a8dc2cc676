# Tests mirror the source tree: tests/<folder>/ holds the tests of <folder>/.
# teleop_add_gtest(NAME SOURCES a.cpp ... LIBS teleop::x ...): one GoogleTest executable, its
# cases registered with CTest one by one. CTest runs cases in parallel; a case that uses DDS
# reserves its domains at run time (tests/support/dds_domain.hpp), so no two share one.
include(GoogleTest)
function(teleop_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_features(${name} PRIVATE cxx_std_23)
  teleop_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# teleop_add_benchmark(NAME SOURCES a.cpp ... LIBS ...): a Google Benchmark executable, built
# with the project but never run by ctest (benchmarks are run on purpose: tests/bench/report.sh).
function(teleop_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_compile_features(${name} PRIVATE cxx_std_23)
  teleop_set_warnings(${name})
endfunction()

if(TELEOP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(support)

if(TELEOP_BUILD_TESTS)
  add_subdirectory(core)
  add_subdirectory(kinematics)
  add_subdirectory(can)
  add_subdirectory(canopen)
  add_subdirectory(uml)
  add_subdirectory(dynamics)
  add_subdirectory(control)
  add_subdirectory(vehicle)
  add_subdirectory(cueing)
  add_subdirectory(slave)
  add_subdirectory(master)
  add_subdirectory(dds)
  add_subdirectory(mcap)
  add_subdirectory(spy)
  add_subdirectory(ecosystem)
  add_subdirectory(deploy)
  add_subdirectory(system)
  add_subdirectory(demo)
  add_subdirectory(soak)
endif()
if(TELEOP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
