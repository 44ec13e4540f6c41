# A serial line over termios (RAII port, raw mode, timed reads and writes), its config, and a
# pseudo-terminal pair for tests of whatever sits on the line.
add_library(mwd_serial
  source/serial_config.cpp
  source/serial_config_yaml.cpp
  source/serial_flags.cpp
  source/serial_port.cpp
)
add_library(mwd::serial ALIAS mwd_serial)
target_include_directories(mwd_serial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_serial PUBLIC mwd::core yaml-cpp PRIVATE mwd::runtime CLI11::CLI11 mwd_warnings)

# openpty() for tests: a real pty pair. Kept out of mwd_serial so no service links libutil.
add_library(mwd_serial_test_support source/test_support/pty_pair.cpp)
add_library(mwd::serial_test_support ALIAS mwd_serial_test_support)
target_link_libraries(mwd_serial_test_support PUBLIC mwd::serial PRIVATE util mwd_warnings)
