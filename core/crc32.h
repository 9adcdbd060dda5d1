// CRC-32 (IEEE 802.3 polynomial, as zlib and PNG), for record integrity in append-only logs.
#pragma once

#include <cstddef>
#include <cstdint>

namespace clrvis {

// crc of data[n], continuing from `crc` (0 to start).
uint32_t Crc32(const void* data, size_t n, uint32_t crc = 0);

}  // namespace clrvis
