#pragma once
// Rewrites a truncated or damaged MCAP file into a valid, indexed one: every message the reader
// can still read (in log-time order), with its schemas and channels.
//
// What can fail: kInvalidArgument (the input is not MCAP, or in_path and out_path are the same
// file), kIoError (input cannot be opened, output cannot be written). Damage in the input is not
// a failure: it is counted (chunks_lost) and described in problems.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/mcap/mcap_writer.hpp"

namespace mwd::mcap {

struct RecoverReport {
  std::uint64_t messages_recovered = 0, chunks_recovered = 0, chunks_lost = 0;
  std::vector<std::string> problems;
};

core::Result<RecoverReport> recover(const std::string& in_path, const std::string& out_path,
                                    const WriterOptions& options);

// The same from an MCAP file in memory into `out` (both held by the caller; they must differ).
// Fails as recover does, kInvalidArgument for bad magic.
core::Result<RecoverReport> recover_memory(const std::uint8_t* data, std::size_t size,
                                           std::vector<std::uint8_t>& out,
                                           const WriterOptions& options);

}  // namespace mwd::mcap
