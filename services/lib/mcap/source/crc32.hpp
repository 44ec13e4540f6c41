#pragma once
// CRC-32 with the zlib/IEEE polynomial (reflected 0xEDB88320), as MCAP uses for chunks, the data
// section and the summary. Cannot fail.

#include <cstddef>
#include <cstdint>

namespace mwd::mcap::detail {

// Continues a CRC: start with crc = 0; crc32_update(crc32_update(0, a), b) == crc32(a + b).
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace mwd::mcap::detail
