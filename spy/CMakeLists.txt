# teleop-spy: the debugging tool. The project's types are compiled in (dynamic type discovery
# is fragile in Fast DDS 2.9.1).
add_library(teleop_spy_lib STATIC
  src/discovery.cpp
  src/message_json.cpp
  src/recorder.cpp
  src/replay.cpp
  src/stream_stats.cpp)
add_library(teleop::spy_lib ALIAS teleop_spy_lib)
target_compile_features(teleop_spy_lib PUBLIC cxx_std_23)
target_include_directories(teleop_spy_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_spy_lib
  PUBLIC teleop::dds teleop::messages teleop::mcap nlohmann_json::nlohmann_json
  PRIVATE teleop::core teleop::idl fastrtps fastcdr)
teleop_set_warnings(teleop_spy_lib)

add_executable(teleop-spy src/main.cpp)
target_link_libraries(teleop-spy PRIVATE teleop::spy_lib teleop::dds_cli teleop::core fastrtps
  Threads::Threads)
teleop_set_warnings(teleop-spy)
install(TARGETS teleop-spy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT common)
add_subdirectory(view)
