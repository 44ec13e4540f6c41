# The MCAP file format (https://mcap.dev/spec): writer, reader that survives truncated and damaged
# files, and recovery. Pure: the standard library, libzstd, liblz4 and mwd::core only, so the
# recorder, the replayer, the file tool and the fuzz build can all share it.
find_package(zstd CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MWD_LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(mwd_mcap
  source/compression.cpp
  source/mcap_reader.cpp
  source/readable_bytes.cpp
  source/reader_chunks.cpp
  source/reader_merge.cpp
  source/reader_scan.cpp
  source/reader_summary.cpp
  source/mcap_recover.cpp
  source/mcap_types.cpp
  source/mcap_writer.cpp
)
add_library(mwd::mcap ALIAS mwd_mcap)
target_include_directories(mwd_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_mcap
  PUBLIC mwd::core
  PRIVATE zstd::libzstd_shared PkgConfig::MWD_LZ4 mwd_warnings)
