#pragma once
// CRC-32 with the zlib/IEEE polynomial (reflected 0xEDB88320): what MCAP uses for chunks, the
// data section and the summary, and what the solver's journal checks each slot with. Cannot fail.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mwd::base {
namespace crc32_detail {

// Slicing-by-8 tables: eight bytes per step keeps the CRC well below the cost of reading.
using Tables = std::array<std::array<std::uint32_t, 256>, 8>;

inline Tables make_tables() {
  Tables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? (c >> 1) ^ 0xEDB88320U : c >> 1;
    t[0][i] = c;
  }
  for (std::uint32_t i = 0; i < 256; ++i) {
    for (std::size_t s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFU];
  }
  return t;
}

inline const Tables& tables() {
  static const Tables kTables = make_tables();
  return kTables;
}

}  // namespace crc32_detail

// Continues a CRC: start with crc = 0; crc32_update(crc32_update(0, a), b) == crc32(a + b).
inline std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size) {
  const crc32_detail::Tables& t = crc32_detail::tables();
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::uint32_t c = ~crc;
  while (size >= 8) {
    const std::uint32_t lo =
        (static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24) ^
        c;
    c = t[7][lo & 0xFFU] ^ t[6][(lo >> 8) & 0xFFU] ^ t[5][(lo >> 16) & 0xFFU] ^ t[4][lo >> 24] ^
        t[3][p[4]] ^ t[2][p[5]] ^ t[1][p[6]] ^ t[0][p[7]];
    p += 8;
    size -= 8;
  }
  while (size-- > 0) c = t[0][(c ^ *p++) & 0xFFU] ^ (c >> 8);
  return ~c;
}

}  // namespace mwd::base
