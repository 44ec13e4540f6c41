# libFuzzer targets (MWD_BUILD_FUZZERS, clang only); run them with run_fuzzers.sh.
#
# libFuzzer learns from coverage, so the libraries under test are instrumented as well as the
# targets: they get -fsanitize=fuzzer-no-link,address,undefined here, whichever way the build was
# configured (the `fuzz` preset or tests/run.sh's plain -D options), and pass the sanitizer
# runtimes on to whatever links them (the tools, in a fuzz build). Only the fuzz targets link
# libFuzzer itself.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "MWD_BUILD_FUZZERS needs clang (libFuzzer); fuzz targets are not built with "
                  "${CMAKE_CXX_COMPILER_ID}")
  return()
endif()

set(MWD_FUZZ_SANITIZERS -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

# mwd_fuzz_instrument(<library>): coverage and sanitizers for a library under test.
function(mwd_fuzz_instrument library)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                            ${MWD_FUZZ_SANITIZERS})
  target_link_options(${library} INTERFACE -fsanitize=address,undefined)
endfunction()

# mwd_add_fuzzer(<name> LIBS <targets...>): <name>.cpp as a libFuzzer binary in bin/.
function(mwd_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined
                                         ${MWD_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} mwd_warnings)
endfunction()

mwd_fuzz_instrument(mwd_core)
mwd_add_fuzzer(fuzz_legacy_frame_decoder LIBS mwd::core)

# mwd::common is built with the tools (MWD_BUILD_TOOLS).
if(TARGET mwd_common)
  mwd_fuzz_instrument(mwd_common)
  mwd_add_fuzzer(fuzz_csv_reader LIBS mwd::common)
else()
  message(WARNING "mwd::common is not built (MWD_BUILD_TOOLS=OFF): fuzz_csv_reader skipped")
endif()

# The MCAP reader and recover (services/lib/mcap, built in every configuration).
mwd_fuzz_instrument(mwd_mcap)
mwd_add_fuzzer(fuzz_mcap_reader LIBS mwd::mcap)
