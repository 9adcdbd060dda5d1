// Writes the fuzzer's seed corpus: small, valid captures from the project's own writer (zstd
// and uncompressed chunks, several channels, files cut short), so the fuzzer
// starts from the structures it is meant to break. Usage: mcap_fuzz_seeds DIR
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "core/mcap/mcap.h"

namespace {

int Write(const std::string& path, const std::string& compression, int messages) {
  clrvis::mcap::WriterOptions o;
  o.compression = compression;
  o.chunk_size = 256;  // several chunks even for a few messages
  o.profile = "clrvis";
  auto w = clrvis::mcap::McapWriter::Open(path, o);
  if (!w.ok()) return std::fprintf(stderr, "%s\n", w.status().ToString().c_str()), 1;
  const uint16_t schema =
      *(*w)->AddSchema("clrvis::msg::StateMap", "omgidl", "struct S { long x; };");
  const uint16_t a = *(*w)->AddChannel("clrvis/StateMap", schema, "cdr", {{"qos", "events"}});
  const uint16_t b = *(*w)->AddChannel("clrvis/NodeStatus", schema, "cdr", {{"qos", "status"}});
  for (int k = 0; k < messages; ++k) {
    clrvis::mcap::Message m;
    m.channel_id = k % 3 == 0 ? b : a;
    m.sequence = static_cast<uint32_t>(k);
    m.log_time = m.publish_time = 1000000000ull + 1000ull * static_cast<uint64_t>(k);
    m.data = std::string(8 + k * 7 % 40, static_cast<char>('a' + k % 26));
    if (!(*w)->Write(m).ok()) return 1;
  }
  return (*w)->Close().ok() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: mcap_fuzz_seeds DIR\n"), 2;
  const std::string dir = argv[1];
  const int bad = Write(dir + "/zstd.mcap", "zstd", 12) + Write(dir + "/none.mcap", "", 12) +
                  Write(dir + "/one.mcap", "zstd", 1);
  // and cut short, as a killed recorder leaves them (no summary, a torn last record)
  std::ifstream in(dir + "/none.mcap", std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/cut-half.mcap", std::ios::binary) << whole.substr(0, whole.size() / 2);
  std::ofstream(dir + "/cut-late.mcap", std::ios::binary) << whole.substr(0, whole.size() * 7 / 8);
  return bad == 0 ? 0 : 1;
}
