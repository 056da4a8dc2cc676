# The DDS adapter: participants from the XML profiles, typed writers and readers that convert
# between the generated wire types (teleop::idl) and the plain message structs
# (teleop::messages). Only this library and the apps' wiring see Fast DDS.

# The conversions between the wire types and the message structs (header-only), for the
# adapter and for the tests and benchmarks of the conversions.
add_library(teleop_dds_wire INTERFACE)
add_library(teleop::dds_wire ALIAS teleop_dds_wire)
target_include_directories(teleop_dds_wire INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/wire/include>)
target_compile_features(teleop_dds_wire INTERFACE cxx_std_23)
target_link_libraries(teleop_dds_wire INTERFACE teleop::idl teleop::messages fastrtps fastcdr)

add_library(teleop_dds
  src/clock.cpp
  src/default_profiles_path.cpp
  src/health_publisher.cpp
  src/participant.cpp
  src/reader.cpp
  src/register_types.cpp
  src/security.cpp
  src/serialized.cpp
  src/status.cpp
  src/topics.cpp
  src/writer.cpp)
add_library(teleop::dds ALIAS teleop_dds)
target_compile_features(teleop_dds PUBLIC cxx_std_23)
target_include_directories(teleop_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# The public headers name Fast DDS types only by forward declaration; users that reach for
# Participant::Native() (the spy) link fastrtps themselves.
target_link_libraries(teleop_dds
  PUBLIC teleop::messages teleop::core
  PRIVATE teleop::dds_wire teleop::idl fastrtps fastcdr OpenSSL::Crypto Threads::Threads)
# The installed copy is found by teleop::DefaultDeployDir (common/core).
target_compile_definitions(teleop_dds PRIVATE TELEOP_SOURCE_DDS_DIR="${TELEOP_SOURCE_DDS_DIR}"
  TELEOP_INSTALLED_CONFIG_DIR="${TELEOP_INSTALLED_CONFIG_DIR}")
teleop_set_warnings(teleop_dds)

# The DDS command-line options of every binary that joins the domain (CLI11).
add_library(teleop_dds_cli src/cli_options.cpp)
add_library(teleop::dds_cli ALIAS teleop_dds_cli)
target_compile_features(teleop_dds_cli PUBLIC cxx_std_23)
target_link_libraries(teleop_dds_cli PUBLIC teleop::dds CLI11::CLI11)
teleop_set_warnings(teleop_dds_cli)
