# btwsim — bridge–traffic–wind ride comfort simulator.
# One library per src/ module (btw_<module>), the umbrella `btw`, the program
# `btwsim`, and the tests under tests/ (one cmocka program per test_*.c).
cmake_minimum_required(VERSION 3.18)
project(btwsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g")
add_compile_options(-Wall -Wextra -Werror)

option(BTW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(BTW_SANITIZE)
  # float-cast-overflow is not part of "undefined": a double out of an
  # integer's range converted to it (issue 9) is caught only when named
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
# UndefinedBehaviorSanitizer alone, with float-cast-overflow: the clang build
# of tools/test.sh --sanitize (a second compiler's checks over the parsers).
option(BTW_UBSAN "Build with UndefinedBehaviorSanitizer (and float-cast-overflow) only" OFF)
if(BTW_UBSAN)
  add_compile_options(-fsanitize=undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=undefined,float-cast-overflow)
endif()

# libFuzzer targets (tests/fuzz, docs/fuzzing.md; tools/fuzz.sh): clang
# only; every library is instrumented for coverage, with ASan and UBSan.
option(BTW_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(BTW_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BTW_FUZZ needs clang: CC=clang CXX=clang++ cmake -DBTW_FUZZ=ON (tools/fuzz.sh does it)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow
                      -fno-sanitize-recover=undefined,float-cast-overflow -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

include(cmake/Dependencies.cmake)

# Where the program finds its shipped data (XSD, vtypes, scenarios): the
# source tree, so a build runs in place; BTW_DATA_DIR in the environment wins.
set(BTW_DATA_DIR "${CMAKE_SOURCE_DIR}")
configure_file(src/core/version.h.in ${CMAKE_BINARY_DIR}/generated/btw_version.h @ONLY)

add_subdirectory(src)

enable_testing()
add_subdirectory(tests)
add_subdirectory(tools/bench)
