# Every build option of the project, in one place.
# The dependency rule's check: only the base library, the attitude core and their tests, with
# Eigen and GoogleTest as the only packages (tests/run.sh builds it in build-core/).
option(MWD_CORE_ONLY "Build only mwd::base, mwd::core and their tests (Eigen and std only)" OFF)
option(MWD_BUILD_TOOLS "Build the command-line tools (mwd-solve, mwd-turntable, ...)" ON)
option(MWD_BUILD_SERVICES "Build the rig's services (acquisition, solver, gateway) and their tools" ON)
option(MWD_WITH_FASTDDS "Fast DDS transport backend (needs fastrtps, fastcdr, fastddsgen)" ON)
option(MWD_BUILD_TESTS "Build the unit and integration tests" ON)
option(MWD_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(MWD_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(MWD_WERROR "Treat compiler warnings as errors" OFF)
option(MWD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
