cmake_minimum_required(VERSION 3.22)
project(orthocast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# CGAL is only usable at speed with optimisation on; default to Release.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(ORTHOCAST_BUILD_TESTS "Build the GoogleTest suite" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer over everything (CI runs the tests so, beside the plain build).
option(ORTHOCAST_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer targets for the scan readers and the JSON parsers (clang only; validation/fuzz.sh drives them).
option(ORTHOCAST_FUZZ "Build the libFuzzer targets (tests/fuzz; needs clang)" OFF)
if(ORTHOCAST_SANITIZE OR ORTHOCAST_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ORTHOCAST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ORTHOCAST_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(NLopt REQUIRED)
find_package(fmt REQUIRED)

# Aggregates are initialised partly on purpose (schema tables, load specs: the members left out keep their
# defaults), which -Wextra's missing-field-initializers would flag everywhere.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)

add_subdirectory(geometry)
add_subdirectory(fem)
add_subdirectory(optimize)
add_subdirectory(tools)
add_subdirectory(validation)

if(ORTHOCAST_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
