# teleop-view: the protocol units alone (GoogleTest), then the server against real publishers
# with Node tests on @foxglove/ws-protocol and headless Chromium (view_test.sh).
teleop_add_gtest(view_protocol_test SOURCES foxglove_protocol_test.cpp json_schema_test.cpp
  LIBS teleop::view_lib)
teleop_add_gtest(view_platform_scene_test SOURCES platform_scene_test.cpp
  LIBS teleop::view_scene_lib teleop::test_thesis_platform)

add_test(NAME view.protocol
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh protocol ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR} 18710 18711 ${CMAKE_CURRENT_BINARY_DIR}/protocol)
set_tests_properties(view.protocol PROPERTIES TIMEOUT 180)
add_test(NAME view.page
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh page ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR} 18720 18721 ${CMAKE_CURRENT_BINARY_DIR}/page)
set_tests_properties(view.page PROPERTIES TIMEOUT 240)
add_test(NAME view.secured
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh secured ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR} 18750 18751 ${CMAKE_CURRENT_BINARY_DIR}/secured)
set_tests_properties(view.secured PROPERTIES TIMEOUT 180)

# Label view: ctest -L view (docs/testing.md).
set_tests_properties(view.protocol view.page view.secured PROPERTIES LABELS view)
