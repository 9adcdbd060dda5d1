// `clrvis record` as a real process over real DDS: what this test publishes on the run's
// partition ends up in the capture, one channel per topic with the IDL as its omgidl schema,
// each payload exactly the CDR that was sent (it decodes back to the sample); npm's
// @mcap/core reads the capture alike; a recorder killed with SIGKILL leaves a file that is read
// up to its last complete chunk; and a recorder that does not meet a run's roles in time makes
// a new participant and records no sample twice.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/dds/endpoint.h"
#include "core/mcap/mcap.h"
#include "tests/support/processes.h"
#include "tests/support/samples.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

class RecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = testing::UniqueDomainId() + 26;
    file_ = ::testing::TempDir() + "/record_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".mcap";
    dds::ParticipantOptions o;
    o.domain_id = domain_;
    o.partition = testing::UniquePartition();
    participant_ = std::move(dds::Participant::Create(o)).value();
    frames_ = std::move(dds::Writer<msg::LabelFrame>::Create(participant_.get())).value();
    maps_ = std::move(dds::Writer<msg::StateMap>::Create(participant_.get())).value();
    auto p = testing::StartProcess({testing::BuiltProgram("deploy/clrvis"), "record", "--out",
                                    file_, "--domain", std::to_string(domain_), "--partition",
                                    testing::UniquePartition()});
    ASSERT_TRUE(p.has_value());
    recorder_.emplace(std::move(*p));
    ASSERT_TRUE(frames_->WaitForReaders(1, 30s).ok());
    ASSERT_TRUE(maps_->WaitForReaders(1, 30s).ok());
  }
  void Publish(int frames) {
    for (int k = 0; k < frames; ++k) ASSERT_TRUE(frames_->Write(testing::SampleLabelFrame(k)).ok());
    ASSERT_TRUE(maps_->Write(testing::SampleStateMap(4)).ok());
    ASSERT_TRUE(frames_->WaitForAcknowledgments(20s).ok());
    ASSERT_TRUE(maps_->WaitForAcknowledgments(20s).ok());
  }

  int domain_ = 0;
  std::string file_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Writer<msg::StateMap>> maps_;
  std::optional<ChildProcess> recorder_;
};

TEST_F(RecordTest, TheCaptureHoldsWhatWasSentAsSent) {
  Publish(40);
  recorder_->Signal(SIGINT);
  ASSERT_EQ(recorder_->Wait(20s), std::optional<int>(0));
  auto r = mcap::McapReader::Open(file_);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE((*r)->has_summary());
  std::map<std::string, uint16_t> channel;
  for (const auto& [id, c] : (*r)->channels()) {
    channel[c.topic] = id;
    EXPECT_EQ(c.message_encoding, "cdr");
    const mcap::Schema& s = (*r)->schemas().at(c.schema_id);
    EXPECT_EQ(s.encoding, "omgidl");
    EXPECT_NE(s.data.find("struct LabelFrame"), std::string::npos);  // the IDL itself
  }
  ASSERT_EQ(channel.count("clrvis/LabelFrame"), 1u);
  EXPECT_EQ(r->get()->channels().at(channel["clrvis/LabelFrame"]).metadata.at("qos"), "frames");
  EXPECT_EQ((*r)->statistics().channel_message_counts.at(channel["clrvis/LabelFrame"]), 40u);
  EXPECT_EQ((*r)->statistics().channel_message_counts.at(channel["clrvis/StateMap"]), 1u);
  // each payload is the CDR of what was sent: it decodes back to the very sample
  int frames = 0;
  msg::LabelFramePubSubType type;
  ASSERT_TRUE((*r)->ReadMessages([&](const mcap::Message& m) {
                    if (m.channel_id != channel["clrvis/LabelFrame"]) return true;
                    eprosima::fastrtps::rtps::SerializedPayload_t payload(
                        static_cast<uint32_t>(m.data.size()));
                    std::memcpy(payload.data, m.data.data(), m.data.size());
                    payload.length = static_cast<uint32_t>(m.data.size());
                    msg::LabelFrame f;
                    EXPECT_TRUE(type.deserialize(&payload, &f));
                    EXPECT_EQ(f, testing::SampleLabelFrame(frames)) << frames;
                    EXPECT_GT(m.publish_time, 0u);
                    ++frames;
                    return true;
                  })
                  .ok());
  EXPECT_EQ(frames, 40);
  // and another implementation reads it alike
  const std::string expected = file_ + ".json";
  std::ofstream(expected) << nlohmann::json{
      {"schemas", {{"clrvis::msg::LabelFrame", "omgidl"}, {"clrvis::msg::StateMap", "omgidl"}}},
      {"channels", {{"clrvis/LabelFrame", 40}, {"clrvis/StateMap", 1}}},
      {"message_encoding",
       "cdr"}}.dump();
  auto node = testing::StartProcess(
      {CLRVIS_NODE, std::string(CLRVIS_SOURCE_DIR) + "/tests/mcap_js/check.mjs", file_, expected});
  ASSERT_TRUE(node.has_value());
  EXPECT_EQ(node->Wait(60s), std::optional<int>(0));
}

TEST_F(RecordTest, ARecorderKilledOutrightLeavesAReadableCapture) {
  Publish(30);
  std::this_thread::sleep_for(2500ms);  // the recorder writes its chunk at least every second
  recorder_->Signal(SIGKILL);
  recorder_->Wait(10s);
  auto r = mcap::McapReader::Open(file_);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE((*r)->has_summary());
  EXPECT_FALSE((*r)->truncation().empty());
  size_t n = 0;
  ASSERT_TRUE((*r)->ReadMessages([&](const mcap::Message&) { return ++n, true; }).ok());
  EXPECT_EQ(n, 31u);  // all of them were in a chunk on disk before the kill
}

// Replaying the capture publishes the same samples, in their order, to live readers.
TEST_F(RecordTest, ReplayPublishesTheCaptureAsRecorded) {
  Publish(25);
  recorder_->Signal(SIGINT);
  ASSERT_EQ(recorder_->Wait(20s), std::optional<int>(0));
  dds::ParticipantOptions o;
  o.domain_id = domain_;
  o.partition = testing::UniquePartition() + "-replay";
  auto p = std::move(dds::Participant::Create(o)).value();
  auto frames = std::move(dds::Reader<msg::LabelFrame>::Create(p.get())).value();
  auto maps = std::move(dds::Reader<msg::StateMap>::Create(p.get())).value();
  auto replay = testing::StartProcess({testing::BuiltProgram("deploy/clrvis"), "replay", file_,
                                       "--as-fast-as-possible", "--topics",
                                       "clrvis/LabelFrame,clrvis/StateMap", "--domain",
                                       std::to_string(domain_), "--partition", o.partition});
  ASSERT_TRUE(replay.has_value());
  for (int k = 0; k < 25; ++k) {
    msg::LabelFrame f;
    ASSERT_TRUE(frames->TakeWithin(20s, &f).ok()) << k;
    EXPECT_EQ(f, testing::SampleLabelFrame(k));
  }
  msg::StateMap m;
  ASSERT_TRUE(maps->TakeWithin(20s, &m).ok());
  EXPECT_EQ(m, testing::SampleStateMap(4));
  EXPECT_EQ(replay->Wait(60s), std::optional<int>(0));
}

// A recorder that discovered one of a run's nodes (a learner, of whose topics it publishes only
// PolicyWeights) but met none of the other node roles whose topics it records (not up here, as
// if their handshakes never finished) makes a
// new participant past dds.discovery_deadline_s (2 s here) and says so; the learner's
// transient-local policy, handed to both participants, is in the capture once, and the one sent
// after it as well.
TEST(RecorderDiscoveryTest, ARunsRoleNotMetGivesANewParticipantAndNoSampleTwice) {
  const int domain = testing::UniqueDomainId() + 27;
  const std::string partition = testing::UniquePartition();
  const std::string base = ::testing::TempDir() + "/record_discovery_" + std::to_string(getpid());
  std::system(("rm -rf " + base + " && mkdir -p " + base).c_str());
  std::ofstream(base + "/config.yaml") << "dds: {discovery_deadline_s: 2}\n";
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.partition = partition;
  o.role = "learner";
  auto learner = std::move(dds::Participant::Create(o)).value();
  auto policies = std::move(dds::Writer<msg::PolicyWeights>::Create(learner.get())).value();
  ASSERT_TRUE(policies->Write(testing::SamplePolicyWeights(1, 1000)).ok());
  auto recorder = testing::StartClrvis("record --out " + base + "/c.mcap --config " + base +
                                           "/config.yaml --domain " + std::to_string(domain) +
                                           " --partition " + partition,
                                       base + "/record.log");
  ASSERT_TRUE(recorder.has_value());
  ASSERT_TRUE(testing::WaitForLog(base + "/record.log", "a new participant (1)"))
      << testing::ReadFile(base + "/record.log");
  EXPECT_NE(testing::ReadFile(base + "/record.log")
                .find("(learner: 1 participant(s) discovered, unmatched on "
                      "clrvis/RewardModelWeights, clrvis/SampleRequest, clrvis/NodeStatus; "
                      "embedder: 0 participant(s) discovered"),
            std::string::npos)
      << testing::ReadFile(base + "/record.log");
  ASSERT_TRUE(policies->WaitForReaders(2, 30s).ok());  // the new participant's reader too
  ASSERT_TRUE(policies->Write(testing::SamplePolicyWeights(2, 1000)).ok());
  ASSERT_TRUE(policies->WaitForAcknowledgments(20s).ok());
  recorder->Signal(SIGINT);
  ASSERT_EQ(recorder->Wait(20s), std::optional<int>(0)) << testing::ReadFile(base + "/record.log");
  auto r = mcap::McapReader::Open(base + "/c.mcap");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  std::vector<uint64_t> versions;
  msg::PolicyWeightsPubSubType type;
  ASSERT_TRUE((*r)->ReadMessages([&](const mcap::Message& m) {
                    if ((*r)->channels().at(m.channel_id).topic != "clrvis/PolicyWeights") {
                      return true;
                    }
                    eprosima::fastrtps::rtps::SerializedPayload_t payload(
                        static_cast<uint32_t>(m.data.size()));
                    std::memcpy(payload.data, m.data.data(), m.data.size());
                    payload.length = static_cast<uint32_t>(m.data.size());
                    msg::PolicyWeights w;
                    EXPECT_TRUE(type.deserialize(&payload, &w));
                    versions.push_back(w.version());
                    return true;
                  })
                  .ok());
  EXPECT_EQ(versions, (std::vector<uint64_t>{1, 2}));
  EXPECT_NE(testing::ReadFile(base + "/record.log").find("recorded once"), std::string::npos)
      << testing::ReadFile(base + "/record.log");
}

}  // namespace
}  // namespace clrvis
