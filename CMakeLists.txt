cmake_minimum_required(VERSION 3.20)
project(facexfer VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Retarget facial expressions between face meshes of any topology")

# Release unless the user asks otherwise: CI and benchmarks measure optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FACEXFER_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(FACEXFER_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(FACEXFER_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FACEXFER_FUZZ "Build libFuzzer targets for the parsers (needs clang)" OFF)
option(FACEXFER_CORE_ONLY "Build only src/core, its CLI-free tests and fuzzers (sanitizer/fuzz builds)" OFF)
option(FACEXFER_WERROR "Treat warnings as errors" OFF)

# System files facexfer reads at run time (Debian's packages by default); they end up in the
# generated core/config.h.
set(FACEXFER_DLIB_MODEL "/usr/share/dlib/shape_predictor_68_face_landmarks.dat" CACHE FILEPATH
    "dlib's 68-point shape predictor (Debian libdlib-data)")
set(FACEXFER_FACE_CASCADE "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml" CACHE FILEPATH
    "OpenCV's Haar frontal-face cascade (Debian opencv-data)")
set(FACEXFER_THREE_JS_DIR "/usr/share/javascript/three" CACHE PATH
    "three.js with its examples/js classic scripts, copied next to batch reports (Debian libjs-three)")
# Directory the tests and benchmarks read real data from; tests fail (not skip) when CI is set
# and it is missing.
set(FACEXFER_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Location of the shared data/bench folder")
get_filename_component(FACEXFER_SHARED_DIR "${FACEXFER_SHARED_DIR}" ABSOLUTE)

set(FACEXFER_GENERATED_INCLUDE "${PROJECT_BINARY_DIR}/include")
configure_file(src/core/config.h.in "${FACEXFER_GENERATED_INCLUDE}/core/config.h" @ONLY)
# The built-in template look file, compiled in (so an installed or moved binary has it).
file(READ data/template_materials.json FACEXFER_TEMPLATE_MATERIALS_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS data/template_materials.json)
configure_file(src/pipeline/builtin_template_materials.h.in
               "${FACEXFER_GENERATED_INCLUDE}/pipeline/builtin_template_materials.h" @ONLY)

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
include(GNUInstallDirs)
set(FACEXFER_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/facexfer")

# facexfer_module(NAME): the facexfer_NAME library's include directories in the build tree and
# once installed, its facexfer::NAME alias, and its place in the export set.
function(facexfer_module name root)
  target_include_directories(facexfer_${name} PUBLIC $<BUILD_INTERFACE:${root}> $<INSTALL_INTERFACE:${FACEXFER_INSTALL_INCLUDEDIR}>)
  set_target_properties(facexfer_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(facexfer::${name} ALIAS facexfer_${name})
  install(TARGETS facexfer_${name} EXPORT facexferTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

add_subdirectory(src/core)
if(NOT FACEXFER_CORE_ONLY)
  # Each module is one CMake target around one heavy dependency; dependencies point one way:
  # core <- render <- detect (landmarks and every review picture: the OpenCV module); core <- fit;
  # pipeline uses them all; the CLI uses pipeline.
  add_subdirectory(render)
  add_subdirectory(detect)
  add_subdirectory(fit)
  add_subdirectory(src/pipeline)
  add_subdirectory(src/cli)
  include(cmake/install.cmake)
endif()

if(FACEXFER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FACEXFER_BUILD_BENCHMARKS AND NOT FACEXFER_CORE_ONLY)
  add_subdirectory(benchmarks)
endif()
