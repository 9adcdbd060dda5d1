// A capture written by core/mcap is valid for another implementation: npm's @mcap/core reads
// it (indexed and streamed, CRCs checked) and finds the channels, schemas and message counts
// written, with zstd chunks and without (tests/mcap_js/check.mjs).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/mcap/mcap.h"
#include "tests/support/subprocess.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

TEST(McapJsTest, AnotherImplementationReadsOurCaptures) {
  for (const std::string compression : {"zstd", ""}) {
    const std::string file = ::testing::TempDir() + "/js_" + compression + ".mcap";
    mcap::WriterOptions o;
    o.compression = compression;
    o.chunk_size = 32 << 10;
    auto w = std::move(mcap::McapWriter::Open(file, o)).value();
    const uint16_t frame = *w->AddSchema("clrvis::msg::LabelFrame", "omgidl",
                                         "module clrvis { module msg { struct LabelFrame {}; }; };");
    const uint16_t map = *w->AddSchema("clrvis::msg::StateMap", "omgidl",
                                       "module clrvis { module msg { struct StateMap {}; }; };");
    const uint16_t frames = *w->AddChannel("clrvis/LabelFrame", frame, "cdr", {{"qos", "frames"}});
    const uint16_t maps = *w->AddChannel("clrvis/StateMap", map, "cdr");
    for (uint32_t k = 0; k < 300; ++k) {
      mcap::Message m;
      m.channel_id = k % 100 == 99 ? maps : frames;
      m.sequence = k;
      m.log_time = m.publish_time = 1700000000000000000ull + k * 1000;
      m.data = std::string(2000, static_cast<char>(k));
      ASSERT_TRUE(w->Write(m).ok());
    }
    ASSERT_TRUE(w->Close().ok());
    const std::string expected = file + ".json";
    std::ofstream(expected) << nlohmann::json{
        {"schemas", {{"clrvis::msg::LabelFrame", "omgidl"}, {"clrvis::msg::StateMap", "omgidl"}}},
        {"channels", {{"clrvis/LabelFrame", 297}, {"clrvis/StateMap", 3}}},
        {"message_encoding", "cdr"}}.dump();
    auto node = testing::Subprocess::Start(
        {CLRVIS_NODE, std::string(CLRVIS_SOURCE_DIR) + "/tests/mcap_js/check.mjs", file, expected});
    ASSERT_TRUE(node.has_value());
    EXPECT_EQ(node->Wait(60s), std::optional<int>(0)) << "compression '" << compression << "'";
  }
}

}  // namespace
}  // namespace clrvis
