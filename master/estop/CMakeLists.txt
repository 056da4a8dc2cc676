# teleop-estop: an emergency-stop station of its own (any host of the domain). It shares the
# master's station publisher and DDS options (master/src).
add_executable(teleop-estop main.cpp station_button.cpp)
target_include_directories(teleop-estop PRIVATE ${PROJECT_SOURCE_DIR}/master/src)
target_link_libraries(teleop-estop PRIVATE teleop::master_lib teleop::dds_cli)
teleop_set_warnings(teleop-estop)
install(TARGETS teleop-estop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT master)
