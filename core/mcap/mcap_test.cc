// The MCAP writer and reader: a round trip with zstd, lz4 and no compression over many chunks,
// the summary's statistics (taken from the summary, the data unread until messages are asked
// for), a file cut anywhere still read up to its last complete chunk, and corrupt files refused
// with the offset, not read.
#include "core/mcap/mcap.h"

#include <gtest/gtest.h>

#include <fstream>

namespace clrvis::mcap {
namespace {

std::string Path(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// 600 messages on two channels, ~1 KB each: several 64 KB chunks
void WriteSample(const std::string& path, const std::string& compression) {
  WriterOptions o;
  o.compression = compression;
  o.chunk_size = 64 << 10;
  auto w = std::move(McapWriter::Open(path, o)).value();
  const uint16_t s = *w->AddSchema("clrvis::msg::LabelFrame", "omgidl", "struct LabelFrame {};");
  const uint16_t a = *w->AddChannel("clrvis/LabelFrame", s, "cdr", {{"qos", "frames"}});
  const uint16_t b = *w->AddChannel("clrvis/StateMap", s, "cdr");
  for (uint32_t k = 0; k < 600; ++k) {
    Message m;
    m.channel_id = k % 3 == 0 ? b : a;
    m.sequence = k;
    m.log_time = 1000 + k * 10;
    m.publish_time = 999 + k * 10;
    m.data = std::string(1000 + k % 7, static_cast<char>('a' + k % 26));
    ASSERT_TRUE(w->Write(m).ok());
  }
  ASSERT_TRUE(w->Close().ok());
}

TEST(McapTest, RoundTripsWithAndWithoutCompression) {
  for (const std::string compression : {"zstd", "lz4", ""}) {
    const std::string path = Path("round_" + compression + ".mcap");
    WriteSample(path, compression);
    auto r = McapReader::Open(path);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_TRUE((*r)->has_summary());
    EXPECT_TRUE((*r)->truncation().empty());
    ASSERT_EQ((*r)->channels().size(), 2u);
    EXPECT_EQ((*r)->channels().at(0).topic, "clrvis/LabelFrame");
    EXPECT_EQ((*r)->channels().at(0).metadata.at("qos"), "frames");
    EXPECT_EQ((*r)->schemas().at(1).data, "struct LabelFrame {};");
    const Statistics& s = (*r)->statistics();
    EXPECT_EQ(s.message_count, 600u);
    EXPECT_GT(s.chunk_count, 5u);
    EXPECT_EQ(s.message_start_time, 1000u);
    EXPECT_EQ(s.message_end_time, 1000u + 5990);
    EXPECT_EQ(s.channel_message_counts.at(1), 200u);
    uint32_t next = 0;
    ASSERT_TRUE((*r)->ReadMessages([&](const Message& m) {
                      EXPECT_EQ(m.sequence, next);
                      EXPECT_EQ(m.log_time, 1000u + next * 10);
                      EXPECT_EQ(m.data,
                                std::string(1000 + next % 7, static_cast<char>('a' + next % 26)));
                      ++next;
                      return true;
                    })
                    .ok());
    EXPECT_EQ(next, 600u);
  }
  EXPECT_LT(ReadAll(Path("round_zstd.mcap")).size(), ReadAll(Path("round_.mcap")).size() / 10);
  EXPECT_LT(ReadAll(Path("round_lz4.mcap")).size(), ReadAll(Path("round_.mcap")).size() / 10);
}

// A writer killed mid-file leaves whole chunks then a torn one: all whole chunks are read.
TEST(McapTest, AFileCutShortIsReadUpToItsLastCompleteChunk) {
  const std::string whole = ReadAll((WriteSample(Path("cut.mcap"), "zstd"), Path("cut.mcap")));
  size_t previous = 0;
  for (size_t cut = 20; cut < whole.size() - 64; cut += whole.size() / 37) {
    WriteAll(Path("cut_part.mcap"), whole.substr(0, cut));
    auto r = McapReader::Open(Path("cut_part.mcap"));
    ASSERT_TRUE(r.ok()) << cut << ": " << r.status().ToString();
    size_t n = 0;
    ASSERT_TRUE((*r)->ReadMessages([&](const Message&) { return ++n, true; }).ok());
    // cut in the data: it says so (cut in the summary after Data End, every message is there)
    if (n < 600) {
      EXPECT_FALSE((*r)->truncation().empty()) << cut;
    }
    EXPECT_EQ(n, (*r)->statistics().message_count);
    EXPECT_GE(n, previous);  // more file, never fewer messages
    previous = n;
  }
  EXPECT_GT(previous, 400u);
}

// What a reader opens with and without reading the messages: Open's error, else
// ReadMessages's (a whole file's summary is trusted for what it holds; its chunks are checked
// when read).
Status OpenAndRead(const std::string& path, const ReaderLimits& limits = {}) {
  auto r = McapReader::Open(path, limits);
  if (!r.ok()) return r.status();
  return (*r)->ReadMessages([](const Message&) { return true; });
}

TEST(McapTest, CorruptFilesAreRefusedWithTheOffset) {
  const std::string whole = ReadAll((WriteSample(Path("bad.mcap"), ""), Path("bad.mcap")));
  std::string flipped = whole;
  flipped[whole.size() / 2] ^= 0x5a;  // inside an uncompressed chunk: its CRC no longer fits
  WriteAll(Path("flipped.mcap"), flipped);
  {
    auto r = McapReader::Open(Path("flipped.mcap"));
    ASSERT_TRUE(r.ok()) << r.status().ToString();  // its summary is whole
    EXPECT_EQ((*r)->statistics().message_count, 600u);
    const Status read = (*r)->ReadMessages([](const Message&) { return true; });
    ASSERT_FALSE(read.ok());
    EXPECT_NE(read.message().find("chunk at"), std::string::npos) << read.ToString();
  }
  // without its summary (cut in the footer), Open scans and finds it
  WriteAll(Path("flipped_cut.mcap"), flipped.substr(0, flipped.size() - 4));
  const Status scanned = McapReader::Open(Path("flipped_cut.mcap")).status();
  ASSERT_FALSE(scanned.ok());
  EXPECT_NE(scanned.message().find("chunk at"), std::string::npos) << scanned.ToString();

  WriteAll(Path("notmcap.mcap"), "hello, this is not an MCAP file at all");
  EXPECT_FALSE(McapReader::Open(Path("notmcap.mcap")).ok());
  EXPECT_FALSE(McapReader::Open(Path("missing.mcap")).ok());
  // a chunk declaring a huge uncompressed size: refused before any allocation of that size
  ReaderLimits small;
  small.max_chunk_uncompressed = 1000;
  const Status limited = OpenAndRead(Path("bad.mcap"), small);
  ASSERT_FALSE(limited.ok());
  EXPECT_NE(limited.message().find("more than the limit"), std::string::npos);
  // a summary whose CRC does not fit is not trusted: the data section is scanned
  std::string summary_flipped = whole;
  summary_flipped[whole.size() - 60] ^= 0x01;
  WriteAll(Path("summary_flipped.mcap"), summary_flipped);
  auto r = McapReader::Open(Path("summary_flipped.mcap"));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE((*r)->has_summary());
  EXPECT_EQ((*r)->statistics().message_count, 600u);  // counted
}

}  // namespace
}  // namespace clrvis::mcap
