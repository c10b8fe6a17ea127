cmake_minimum_required(VERSION 3.20)
project(facexfer VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks otherwise: CI and benchmarks measure optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FACEXFER_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FACEXFER_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FACEXFER_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FACEXFER_FUZZ "Build libFuzzer targets for the parsers (needs clang)" OFF)
option(FACEXFER_CORE_ONLY "Build only src/core, its CLI-free tests and fuzzers (sanitizer/fuzz builds)" OFF)
option(FACEXFER_WERROR "Treat warnings as errors" OFF)

add_library(facexfer_warnings INTERFACE)
target_compile_options(facexfer_warnings INTERFACE -Wall -Wextra -Wshadow -Wno-unused-parameter
  -Wno-missing-field-initializers  # designated initialisers of Params structs leave the rest at defaults
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)  # GCC 12 false positive on string operator+ (bug 105329)
if(FACEXFER_WERROR)
  target_compile_options(facexfer_warnings INTERFACE -Werror)
endif()

if(FACEXFER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FACEXFER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FACEXFER_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Directory a test may read real data from; tests fail (not skip) when CI is set and it is missing.
set(FACEXFER_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Location of the shared data/bench folder")
get_filename_component(FACEXFER_SHARED_DIR "${FACEXFER_SHARED_DIR}" ABSOLUTE)

add_subdirectory(src/core)
if(NOT FACEXFER_CORE_ONLY)
  # Modules are added as they gain code; each is one CMake target around one heavy dependency.
  foreach(module render detect fit src/pipeline)
    if(EXISTS "${CMAKE_SOURCE_DIR}/${module}/CMakeLists.txt")
      add_subdirectory(${module})
    endif()
  endforeach()
  add_subdirectory(src/cli)
endif()

if(FACEXFER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FACEXFER_BUILD_BENCHMARKS AND NOT FACEXFER_CORE_ONLY)
  add_subdirectory(benchmarks)
endif()
