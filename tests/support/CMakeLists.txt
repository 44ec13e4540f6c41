# What the tests share (mwd::test_support): child processes run to completion or kept running, a
# temporary directory, a DDS domain id no other test holds, a small tmpfs to fill (full-disk
# tests), a CSV table read by a parser of the tests' own, a WITS level 0 reader.
# The standard library, POSIX and GoogleTest only, so every build has it (core-only included).
add_library(mwd_test_support STATIC
  source/child_process.cpp
  source/csv_table.cpp
  source/process.cpp
  source/spawn.cpp
  source/small_fs.cpp
  source/temp_dir.cpp
  source/test_domain.cpp
)
add_library(mwd::test_support ALIAS mwd_test_support)
target_include_directories(mwd_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_test_support PUBLIC GTest::gtest PRIVATE mwd_warnings)
