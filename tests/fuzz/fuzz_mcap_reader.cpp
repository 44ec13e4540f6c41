// libFuzzer target for the MCAP reader: the input is an MCAP file (or anything else).
// Invariants: nothing crashes or hangs; a file that opens lists its problems rather than
// failing; every message visited belongs to a channel the file declared, with its data inside
// the visit; visiting twice gives the same messages; recover() of whatever opens yields a file
// that opens with no problems.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/mcap/mcap_recover.hpp"

namespace {

#define FUZZ_CHECK(condition)                                                                  \
  do {                                                                                         \
    if (!(condition)) {                                                                        \
      std::fprintf(stderr, "%s:%d: invariant violated: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                            \
    }                                                                                          \
  } while (false)

std::uint64_t count_messages(mwd::mcap::Reader& reader) {
  std::uint64_t count = 0;
  const auto status =
      reader.read_messages({}, [&](const mwd::mcap::MessageView& message,
                                   const mwd::mcap::Channel& channel, const mwd::mcap::Schema*) {
        FUZZ_CHECK(message.channel_id == channel.id);
        FUZZ_CHECK(message.size == 0 || message.data != nullptr);
        if (message.size > 0) {
          volatile std::uint8_t touch = message.data[message.size - 1];  // inside the buffer
          (void)touch;
        }
        ++count;
        return true;
      });
  (void)status;
  return count;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Read from memory, as a file holding the same bytes would be read.
  auto reader = mwd::mcap::Reader::open_memory(data, size);
  if (reader.ok()) {
    const std::uint64_t first = count_messages(reader.value());
    FUZZ_CHECK(count_messages(reader.value()) == first);
    mwd::mcap::WriterOptions options;
    options.compression = mwd::mcap::Compression::kNone;
    std::vector<std::uint8_t> recovered;
    auto report = mwd::mcap::recover_memory(data, size, recovered, options);
    if (report.ok()) {
      auto again = mwd::mcap::Reader::open_memory(recovered.data(), recovered.size());
      FUZZ_CHECK(again.ok());
      FUZZ_CHECK(again.value().problems().empty());
      (void)count_messages(again.value());
    }
  }
  return 0;
}
