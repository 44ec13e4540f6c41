// libFuzzer target for the legacy 7-byte frame codec. Input layout:
//   byte 0        the decoder's header
//   byte 1        how many chunk-size bytes follow (low 4 bits)
//   next n bytes  chunk sizes, cycled (each 0..31; 0 is an empty push)
//   the rest      the serial stream
// The stream is decoded whole, a byte at a time and in the given chunks; the three must agree,
// match a window-by-window oracle, and keep every documented invariant. The first 24 stream
// bytes, read as three doubles, also go through encode and back.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "mwd/core/legacy_frame.hpp"

namespace {

using mwd::core::kLegacyFrameSize;
using mwd::core::LegacyDecoderStats;
using mwd::core::LegacyFrameDecoder;
using mwd::core::LegacyFrameValues;

#define FUZZ_CHECK(condition)                                                                  \
  do {                                                                                         \
    if (!(condition)) {                                                                        \
      std::fprintf(stderr, "%s:%d: invariant violated: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                            \
    }                                                                                          \
  } while (false)

struct Run {
  std::vector<LegacyFrameValues> values;
  LegacyDecoderStats stats;
  std::size_t pending = 0;
};

Run decode(std::uint8_t header, const std::uint8_t* data, std::size_t size,
           const std::vector<std::size_t>& chunks) {
  LegacyFrameDecoder decoder(header);
  Run run;
  if (chunks.empty()) {
    decoder.push(data, size, run.values);
  } else {
    std::size_t offset = 0;
    for (std::size_t i = 0; offset < size; ++i) {
      const std::size_t n = std::min(chunks[i % chunks.size()], size - offset);
      decoder.push(data + offset, n, run.values);
      offset += n;
      FUZZ_CHECK(decoder.pending_bytes() < kLegacyFrameSize);
    }
  }
  run.stats = decoder.stats();
  run.pending = decoder.pending_bytes();
  return run;
}

bool same_values(const LegacyFrameValues& a, const LegacyFrameValues& b) {
  return a.inclination_deg == b.inclination_deg && a.azimuth_deg == b.azimuth_deg &&
         a.toolface_deg == b.toolface_deg;
}

bool same_run(const Run& a, const Run& b) {
  const LegacyDecoderStats& x = a.stats;
  const LegacyDecoderStats& y = b.stats;
  return a.values.size() == b.values.size() &&
         std::equal(a.values.begin(), a.values.end(), b.values.begin(), same_values) &&
         x.frames == y.frames && x.bad_bytes == y.bad_bytes &&
         x.non_bcd_digits == y.non_bcd_digits && x.rejected_frames == y.rejected_frames &&
         x.out_of_range == y.out_of_range && x.truncated_frames == y.truncated_frames &&
         x.rejected_bytes == y.rejected_bytes && a.pending == b.pending;
}

bool is_bcd(std::uint8_t byte) {
  return (byte >> 4) <= 9 && (byte & 0x0F) <= 9;
}

int bcd_value(std::uint8_t high, std::uint8_t low) {
  return (high >> 4) * 1000 + (high & 0x0F) * 100 + (low >> 4) * 10 + (low & 0x0F);
}

// The decoder yields whole tenths divided by ten, nothing in between.
bool is_tenth(double value) {
  return std::round(value * 10.0) / 10.0 == value;
}

void check_invariants(const Run& run, std::size_t size) {
  const LegacyDecoderStats& s = run.stats;
  FUZZ_CHECK(run.values.size() == s.frames);
  FUZZ_CHECK(run.pending < kLegacyFrameSize);
  FUZZ_CHECK(size == kLegacyFrameSize * s.frames + s.bad_bytes + s.rejected_bytes + run.pending);
  FUZZ_CHECK(s.rejected_frames >= s.truncated_frames + s.out_of_range);
  const std::uint64_t non_bcd_frames = s.rejected_frames - s.truncated_frames - s.out_of_range;
  FUZZ_CHECK(s.non_bcd_digits >= non_bcd_frames && s.non_bcd_digits <= 2 * non_bcd_frames);
  FUZZ_CHECK(s.rejected_bytes >= s.rejected_frames);
  FUZZ_CHECK(s.rejected_bytes <= kLegacyFrameSize * s.rejected_frames);
  for (const LegacyFrameValues& v : run.values) {
    FUZZ_CHECK(v.inclination_deg >= 0.0 && v.inclination_deg <= 180.0);
    FUZZ_CHECK(v.azimuth_deg >= 0.0 && v.azimuth_deg < 360.0);
    FUZZ_CHECK(v.toolface_deg >= 0.0 && v.toolface_deg < 360.0);
    FUZZ_CHECK(is_tenth(v.inclination_deg) && is_tenth(v.azimuth_deg) && is_tenth(v.toolface_deg));
  }
}

// With a proper header, a good frame is exactly a header followed by six BCD bytes in range,
// wherever it sits: a header always starts a frame and no BCD byte is a header.
std::vector<LegacyFrameValues> oracle(std::uint8_t header, const std::uint8_t* data,
                                      std::size_t size) {
  std::vector<LegacyFrameValues> frames;
  for (std::size_t i = 0; i + kLegacyFrameSize <= size; ++i) {
    if (data[i] != header) continue;
    if (!std::all_of(data + i + 1, data + i + kLegacyFrameSize, is_bcd)) continue;
    const int inclination = bcd_value(data[i + 1], data[i + 2]);
    const int azimuth = bcd_value(data[i + 3], data[i + 4]);
    const int toolface = bcd_value(data[i + 5], data[i + 6]);
    if (inclination > 1800 || azimuth >= 3600 || toolface >= 3600) continue;
    frames.push_back({inclination / 10.0, azimuth / 10.0, toolface / 10.0});
  }
  return frames;
}

void check_encoder(std::uint8_t header, const std::uint8_t* data, std::size_t size) {
  if (size < 3 * sizeof(double)) return;
  LegacyFrameValues values;
  std::memcpy(&values.inclination_deg, data, sizeof(double));
  std::memcpy(&values.azimuth_deg, data + sizeof(double), sizeof(double));
  std::memcpy(&values.toolface_deg, data + 2 * sizeof(double), sizeof(double));
  const auto in_range = [](double v, double upper, bool open) {
    return std::isfinite(v) && v >= 0.0 && (open ? v < upper : v <= upper);
  };
  const bool valid =
      mwd::core::is_valid_legacy_header(header) && in_range(values.inclination_deg, 180.0, false) &&
      in_range(values.azimuth_deg, 360.0, true) && in_range(values.toolface_deg, 360.0, true);
  const mwd::core::Result<mwd::core::LegacyFrameBytes> frame =
      mwd::core::encode_legacy_frame(values, header);
  FUZZ_CHECK(frame.ok() == valid);
  if (!frame.ok()) {
    FUZZ_CHECK(frame.status().code() == mwd::core::StatusCode::kInvalidArgument);
    FUZZ_CHECK(!frame.status().message().empty());
    return;
  }
  const Run run = decode(header, frame->data(), frame->size(), {});
  FUZZ_CHECK(run.values.size() == 1);
  const auto circle_error = [](double a, double b) {
    const double d = std::fabs(a - b);
    return std::min(d, 360.0 - d);
  };
  constexpr double kHalfTenth = 0.05 + 1e-9;
  FUZZ_CHECK(std::fabs(run.values[0].inclination_deg - values.inclination_deg) <= kHalfTenth);
  FUZZ_CHECK(circle_error(run.values[0].azimuth_deg, values.azimuth_deg) <= kHalfTenth);
  FUZZ_CHECK(circle_error(run.values[0].toolface_deg, values.toolface_deg) <= kHalfTenth);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::uint8_t header = data[0];
  const std::size_t chunk_count = std::min<std::size_t>(data[1] & 0x0F, size - 2);
  std::vector<std::size_t> chunks;
  for (std::size_t i = 0; i < chunk_count; ++i) chunks.push_back(data[2 + i] & 0x1F);
  // A cycle of empty pushes only would never finish.
  if (std::all_of(chunks.begin(), chunks.end(), [](std::size_t n) { return n == 0; })) {
    chunks.clear();
  }
  const std::uint8_t* stream = data + 2 + chunk_count;
  const std::size_t stream_size = size - 2 - chunk_count;

  const Run whole = decode(header, stream, stream_size, {});
  check_invariants(whole, stream_size);
  FUZZ_CHECK(same_run(whole, decode(header, stream, stream_size, {1})));
  FUZZ_CHECK(same_run(whole, decode(header, stream, stream_size, chunks)));

  if (mwd::core::is_valid_legacy_header(header)) {
    const std::vector<LegacyFrameValues> expected = oracle(header, stream, stream_size);
    FUZZ_CHECK(expected.size() == whole.values.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      FUZZ_CHECK(same_values(expected[i], whole.values[i]));
    }
  }

  check_encoder(header, stream, stream_size);
  return 0;
}
