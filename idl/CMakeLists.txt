# The wire contract: IDL files generated at build time by fastddsgen into one static library.
# Generated code is never committed; it lives in the build tree under generated/.
set(TELEOP_IDL_FILES
  driver_controls.idl
  vehicle_state.idl
  ranges.idl
  platform_state.idl
  health.idl)

find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(generated_dir "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(generated_sources "")
set(idl_paths "")
foreach(idl IN LISTS TELEOP_IDL_FILES)
  get_filename_component(stem "${idl}" NAME_WE)
  list(APPEND idl_paths "${CMAKE_CURRENT_SOURCE_DIR}/${idl}")
  foreach(suffix "" PubSubTypes TypeObject)
    list(APPEND generated_sources
      "${generated_dir}/${stem}${suffix}.cxx"
      "${generated_dir}/${stem}${suffix}.h")
  endforeach()
endforeach()

# One fastddsgen run for all files. -replace: otherwise a second run keeps stale files and
# still succeeds. -t: its preprocessor scratch file would otherwise be shared in /tmp between
# parallel builds. -d must exist beforehand.
add_custom_command(
  OUTPUT ${generated_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${generated_dir}" "${generated_dir}/tmp"
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -cs -typeobject
          -t "${generated_dir}/tmp" -d "${generated_dir}" ${idl_paths}
  DEPENDS ${idl_paths}
  COMMENT "fastddsgen: generating the teleop wire types"
  VERBATIM)

# The IDL text itself, for the schemas of recordings (include/teleop/idl/idl_text.hpp).
add_custom_command(
  OUTPUT "${generated_dir}/idl_text.cpp"
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${generated_dir}/idl_text.cpp "-DIDL_FILES=${idl_paths}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/idl_text.cmake"
  DEPENDS ${idl_paths} "${CMAKE_CURRENT_SOURCE_DIR}/idl_text.cmake"
  COMMENT "idl_text: compiling in the IDL text of the wire types"
  VERBATIM)

add_library(teleop_idl STATIC ${generated_sources} "${generated_dir}/idl_text.cpp")
add_library(teleop::idl ALIAS teleop_idl)
# SYSTEM: the generated code trips -Wold-style-cast, which is not ours to fix.
target_include_directories(teleop_idl SYSTEM PUBLIC $<BUILD_INTERFACE:${generated_dir}>)
target_include_directories(teleop_idl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_idl PUBLIC fastcdr fastrtps)
set_target_properties(teleop_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The generated code is C++11; it builds as C++17, which clang 14 (the fuzz build) also accepts
# for it together with Fast DDS's headers.
target_compile_features(teleop_idl PRIVATE cxx_std_17)
