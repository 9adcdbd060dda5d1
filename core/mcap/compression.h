// The chunk compressions of MCAP captures: "zstd" (libzstd), "lz4" (the LZ4 frame format,
// liblz4) and "" (none). Internal to core/mcap.
#pragma once

#include <cstdint>
#include <string>

#include "core/status.h"

namespace clrvis::mcap::internal {

// Whether `compression` is one this build writes and reads.
bool KnownCompression(const std::string& compression);

Status Compress(const std::string& compression, const std::string& raw, std::string* stored);

// Decompresses `stored` into *out, which must come to exactly `size` bytes. The output grows
// only as the data produces it, never to the declared size up front: a chunk that declares
// more than it holds costs what it holds. False if the data is not that.
bool Decompress(const std::string& compression, const std::string& stored, uint64_t size,
                std::string* out);

}  // namespace clrvis::mcap::internal
