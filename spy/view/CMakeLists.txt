# teleop-view: the live view (Foxglove WebSocket protocol + the project's page). websocketpp on
# standalone Asio: both header-only Debian packages, one library for the WebSocket and the HTTP
# side of the same port logic, small enough to read when a hostile client needs handling.
find_package(websocketpp REQUIRED)

add_library(teleop_view_lib STATIC
  src/foxglove_protocol.cpp
  src/foxglove_server.cpp
  src/json_schema.cpp)
add_library(teleop::view_lib ALIAS teleop_view_lib)
# websocketpp 0.8.2's headers are C++17 (C++20 forbids their template-id constructors); the
# library keeps them inside its .cpp files and builds as C++17.
target_compile_features(teleop_view_lib PRIVATE cxx_std_17)
target_include_directories(teleop_view_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_definitions(teleop_view_lib PRIVATE ASIO_STANDALONE)
# teleop::core (for SetupError) is linked without its usage requirements, which would raise the
# library to core's C++23: its headers that this library includes are plain C++17.
target_include_directories(teleop_view_lib PRIVATE
  $<TARGET_PROPERTY:teleop_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(teleop_view_lib
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE $<LINK_ONLY:teleop::core> websocketpp::websocketpp Threads::Threads)
teleop_set_warnings(teleop_view_lib)

# The platform for Foxglove's 3D panel (C++23 like the rest: it reads the message structs).
add_library(teleop_view_scene_lib STATIC src/platform_scene.cpp)
add_library(teleop::view_scene_lib ALIAS teleop_view_scene_lib)
target_include_directories(teleop_view_scene_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(teleop_view_scene_lib PUBLIC cxx_std_23)
target_link_libraries(teleop_view_scene_lib
  PUBLIC teleop::kinematics teleop::messages nlohmann_json::nlohmann_json)
teleop_set_warnings(teleop_view_scene_lib)

set(TELEOP_VIEW_INSTALLED_WEB_DIR ${CMAKE_INSTALL_FULL_DATADIR}/teleop/view)
file(RELATIVE_PATH TELEOP_VIEW_BIN_TO_WEB_DIR ${CMAKE_INSTALL_FULL_BINDIR}
  ${TELEOP_VIEW_INSTALLED_WEB_DIR})
add_executable(teleop-view src/main.cpp)
target_compile_definitions(teleop-view PRIVATE
  TELEOP_VIEW_INSTALLED_WEB_DIR="${TELEOP_VIEW_INSTALLED_WEB_DIR}"
  TELEOP_VIEW_BIN_TO_WEB_DIR="${TELEOP_VIEW_BIN_TO_WEB_DIR}")
target_link_libraries(teleop-view PRIVATE teleop::view_lib teleop::view_scene_lib teleop::spy_lib
  teleop::master_controller teleop::core teleop::dds teleop::dds_cli Threads::Threads)
teleop_set_warnings(teleop-view)
install(TARGETS teleop-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT master)

# The page's folder beside the binary (www/): the project's files and three.js from the npm
# packages of web/ (deploy/install-deps.sh runs npm ci there). Copied on every build, cheaply.
add_custom_target(teleop_view_web ALL
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web
    -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/www -P ${CMAKE_CURRENT_SOURCE_DIR}/copy_web.cmake
  COMMENT "teleop-view: the page's files")
add_dependencies(teleop-view teleop_view_web)
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/www/ DESTINATION ${CMAKE_INSTALL_DATADIR}/teleop/view
  COMPONENT master)
