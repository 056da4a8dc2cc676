# teleop_set_warnings(target): the project's warning set, errors in CI (TELEOP_WERROR), and the
# sanitizers of the debug preset (TELEOP_SANITIZE). Called on every target the project builds.
function(teleop_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast
    -Wnon-virtual-dtor -Woverloaded-virtual -Wdouble-promotion -Wformat=2
    -Wimplicit-fallthrough)
  if(TELEOP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(TELEOP_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
