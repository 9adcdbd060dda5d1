// libFuzzer target for the MCAP reader (core/mcap/mcap.h): any bytes at all are opened as a
// capture and, if that succeeds, every message is read. A crash, a sanitizer report, a
// timeout, or an allocation above libFuzzer's -malloc_limit_mb is a finding; an error Status is
// the expected answer to a corrupt, truncated or oversized file. Built with Debian's clang
// (-fsanitize=fuzzer,address,undefined) by tests/fuzz/CMakeLists.txt; run by mcap_fuzz_test.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/mcap/mcap.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // the production limits: what `clrvis capture info` and replay read with
  auto reader = clrvis::mcap::McapReader::FromBytes(
      std::string(reinterpret_cast<const char*>(data), size), "fuzz input");
  if (!reader.ok()) return 0;
  size_t bytes = 0;
  (void)(*reader)->ReadMessages([&bytes](const clrvis::mcap::Message& m) {
    bytes += m.data.size() + m.channel_id;
    return true;
  });
  for (const auto& [id, channel] : (*reader)->channels()) bytes += channel.topic.size() + id;
  for (const auto& [id, schema] : (*reader)->schemas()) bytes += schema.data.size() + id;
  return bytes == SIZE_MAX ? 1 : 0;  // keeps the reads from being optimised away
}
