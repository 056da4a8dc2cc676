# teleop-estop: an emergency-stop station of its own (any host of the domain). It shares the
# master's station publisher (teleop::master_lib) and DDS options.
add_executable(teleop-estop main.cpp station_button.cpp)
target_link_libraries(teleop-estop PRIVATE teleop::master_lib teleop::dds_cli)
teleop_set_warnings(teleop-estop)
install(TARGETS teleop-estop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT master)
