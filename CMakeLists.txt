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

# The core-only build: base + core + their tests and nothing else, so a core source that
# includes another library's header does not compile (tests/check_core_includes.sh catches what
# the system include path would let through).
if(MWD_CORE_ONLY)
  add_subdirectory(services/lib/base)
  add_subdirectory(services/lib/core)
  if(MWD_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
  endif()
  return()
endif()

# The project version, for every executable's --version.
add_library(mwd_version INTERFACE)
target_compile_definitions(mwd_version INTERFACE MWD_VERSION="${PROJECT_VERSION}")

add_subdirectory(services/lib/base)
add_subdirectory(services/lib/core)
add_subdirectory(services/lib/messages)
add_subdirectory(services/lib/can)
add_subdirectory(services/lib/mcap)
add_subdirectory(services/lib/wits)
if(MWD_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(services/lib/common)
endif()

if(MWD_BUILD_SERVICES)
  if(NOT MWD_BUILD_TOOLS)
    message(FATAL_ERROR "MWD_BUILD_SERVICES needs MWD_BUILD_TOOLS")
  endif()
  find_package(spdlog REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(SQLite3 REQUIRED)
  find_package(Threads REQUIRED)
  if(MWD_WITH_FASTDDS)
    find_package(fastcdr REQUIRED)
    find_package(fastrtps REQUIRED)
    find_package(OpenSSL REQUIRED)  # the security files checked before Fast DDS reads them
    add_subdirectory(idl)
  endif()
  add_subdirectory(services/lib/runtime)
  add_subdirectory(services/lib/transport)
  add_subdirectory(services/lib/serial)
  add_subdirectory(services/lib/log_store)
  add_subdirectory(services/lib/drivers)
  add_subdirectory(services/lib/scenario)
  add_subdirectory(services/can_bridge)
  add_subdirectory(services/acquisition)
  add_subdirectory(services/depth)
  add_subdirectory(services/solver)
  add_subdirectory(gateway)
  add_subdirectory(services/recorder)
endif()

if(MWD_BUILD_TOOLS)
  add_subdirectory(services/lib/service)
  add_subdirectory(surface)
endif()

# The rig: one list of its executables (the demo and deploy/rig.sh use it), install rules and the
# Debian package.
if(MWD_BUILD_SERVICES AND MWD_WITH_FASTDDS)
  include(MwdRig)
endif()

if(MWD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(MWD_BUILD_TESTS AND MWD_BUILD_SERVICES)
  add_subdirectory(tests/vm)
endif()

if(MWD_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(MWD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
