# MCAP (https://mcap.dev/spec): the writer and the reader of teleop-spy's recordings. No DDS
# here: records, chunks, indexes and the summary over plain bytes.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(teleop_mcap
  src/compression.cpp
  src/crc32.cpp
  src/reader.cpp
  src/records.cpp
  src/writer.cpp)
add_library(teleop::mcap ALIAS teleop_mcap)
target_compile_features(teleop_mcap PUBLIC cxx_std_23)
target_include_directories(teleop_mcap PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_mcap PUBLIC teleop::core PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)
teleop_set_warnings(teleop_mcap)
