// A capture written by core/mcap is valid for another implementation: npm's @mcap/core reads
// it (indexed and streamed, CRCs checked) and finds the channels, schemas and message counts
// written, with zstd and lz4 chunks and without (tests/mcap_js/check.mjs).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/mcap/mcap.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

TEST(McapJsTest, AnotherImplementationReadsOurCaptures) {
  for (const std::string compression : {"zstd", "lz4", ""}) {
    const std::string file = ::testing::TempDir() + "/js_" + compression + ".mcap";
    mcap::WriterOptions o;
    o.compression = compression;
    o.chunk_size = 32 << 10;
    auto w = std::move(mcap::McapWriter::Open(file, o)).value();
    const uint16_t frame =
        *w->AddSchema("clrvis::msg::LabelFrame", "omgidl",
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
        {"message_encoding",
         "cdr"}}.dump();
    auto node = testing::StartProcess(
        {CLRVIS_NODE, std::string(CLRVIS_SOURCE_DIR) + "/tests/mcap_js/check.mjs", file, expected});
    ASSERT_TRUE(node.has_value());
    EXPECT_EQ(node->Wait(60s), std::optional<int>(0)) << "compression '" << compression << "'";
  }
}

// ... and so are the committed captures of a real run (tests/data/captures), with what our
// reader counts in them.
TEST(McapJsTest, AnotherImplementationReadsTheCommittedCaptures) {
  for (const std::string name : {"round.mcap", "rollout.mcap"}) {
    const std::string file = std::string(CLRVIS_SOURCE_DIR) + "/tests/data/captures/" + name;
    auto r = mcap::McapReader::Open(file);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_TRUE((*r)->has_summary());
    nlohmann::json schemas = nlohmann::json::object(), channels = nlohmann::json::object();
    for (const auto& [id, c] : (*r)->channels()) {
      schemas[(*r)->schemas().at(c.schema_id).name] = "omgidl";
      channels[c.topic] = (*r)->statistics().channel_message_counts.at(id);
    }
    ASSERT_GE(channels.size(), 3u);
    const std::string expected = ::testing::TempDir() + "/js_" + name + ".json";
    std::ofstream(expected) << nlohmann::json{
        {"schemas", schemas},
        {"channels", channels},
        {"message_encoding",
         "cdr"}}.dump();
    auto node = testing::StartProcess(
        {CLRVIS_NODE, std::string(CLRVIS_SOURCE_DIR) + "/tests/mcap_js/check.mjs", file, expected});
    ASSERT_TRUE(node.has_value());
    EXPECT_EQ(node->Wait(60s), std::optional<int>(0)) << name;
  }
}

}  // namespace
}  // namespace clrvis
