# The fuzz build (preset `fuzz`, TELEOP_FUZZ): every project library is compiled with the
# libFuzzer coverage hooks and AddressSanitizer + UndefinedBehaviorSanitizer, so that a fuzz
# target sees coverage and memory errors in the code it drives; the targets themselves link
# -fsanitize=fuzzer (tests/fuzz). Third-party libraries (yaml-cpp, Fast DDS) stay as Debian
# ships them. libFuzzer exists only in clang.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TELEOP_FUZZ needs clang (the fuzz preset sets clang++-14), "
                      "not ${CMAKE_CXX_COMPILER_ID}")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
# clang 14 implements C++20 concepts except P0848 and so reports __cpp_concepts 201907, for
# which libstdc++ 12 hides std::expected. The project's std::expected types are trivially
# destructible (enums and plain structs), the case that clang 14 compiles correctly.
add_compile_options(-Wno-builtin-macro-redefined -Wno-macro-redefined -D__cpp_concepts=202002L)
