cmake_minimum_required(VERSION 3.22)
project(mwd VERSION 0.1.0 DESCRIPTION "Open measurement-while-drilling middleware" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in build/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(MwdOptions)
include(MwdWarnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The project version, for every executable's --version.
add_library(mwd_version INTERFACE)
target_compile_definitions(mwd_version INTERFACE MWD_VERSION="${PROJECT_VERSION}")

add_subdirectory(services/core)
if(MWD_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(services/common)
  add_subdirectory(surface)
endif()

if(MWD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(MWD_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(MWD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
