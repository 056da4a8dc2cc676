# Plain message structs (SI units in the names) shared by the control code and the DDS adapter.
# Header-only and free of Fast DDS: common/dds converts between these and the wire types. The
# vocabulary they share with the rest (range readings, the leg count) comes from teleop::core.
add_library(teleop_messages INTERFACE)
add_library(teleop::messages ALIAS teleop_messages)
target_include_directories(teleop_messages INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_messages INTERFACE teleop::core)
target_compile_features(teleop_messages INTERFACE cxx_std_23)
