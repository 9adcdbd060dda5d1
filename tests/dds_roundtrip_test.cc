// Every IDL type crosses two real processes over real Fast DDS and comes back intact, and a
// late-joining reader of PolicyWeights gets the latest sample (transient-local, keep-last 1).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <set>
#include <string>
#include <thread>

#include "core/dds/endpoint.h"
#include "tests/support/processes.h"
#include "tests/support/samples.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::StartProcess;

std::unique_ptr<dds::Participant> MakeParticipant(int domain) {
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.partition = testing::UniquePartition();
  options.name = "roundtrip-test";
  auto p = dds::Participant::Create(options);
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? std::move(p).value() : nullptr;
}

template <typename T>
struct Pair {
  std::unique_ptr<dds::Writer<T>> writer;  // on the outbound domain
  std::unique_ptr<dds::Reader<T>> reader;  // on the echo domain
  T sent;
};

// what each type sends (a 4 MiB policy: fragmented)
msg::PolicyWeights SampleOf(dds::MessageTag<msg::PolicyWeights>) {
  return testing::SamplePolicyWeights(7, 1 << 20);
}
msg::RewardModelWeights SampleOf(dds::MessageTag<msg::RewardModelWeights>) {
  return testing::SampleRewardModelWeights(3);
}
msg::RolloutChunk SampleOf(dds::MessageTag<msg::RolloutChunk>) {
  return testing::SampleRolloutChunk(11);
}
msg::SampleRequest SampleOf(dds::MessageTag<msg::SampleRequest>) {
  return testing::SampleSampleRequest(2);
}
msg::LabelFrame SampleOf(dds::MessageTag<msg::LabelFrame>) {
  return testing::SampleLabelFrame(123456789);
}
msg::StateMap SampleOf(dds::MessageTag<msg::StateMap>) { return testing::SampleStateMap(2); }
msg::ClusterRanking SampleOf(dds::MessageTag<msg::ClusterRanking>) {
  return testing::SampleClusterRanking(2);
}
msg::Comparisons SampleOf(dds::MessageTag<msg::Comparisons>) {
  return testing::SampleComparisons(2);
}
msg::NodeStatus SampleOf(dds::MessageTag<msg::NodeStatus>) { return testing::SampleNodeStatus(2); }

template <typename T>
void Open(dds::Participant* out, dds::Participant* back, Pair<T>* pair) {
  const T sample = SampleOf(dds::MessageTag<T>{});
  auto reader = dds::Reader<T>::Create(back);
  ASSERT_TRUE(reader.ok()) << reader.status().ToString();
  pair->reader = std::move(reader).value();
  auto writer = dds::Writer<T>::Create(out);
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  pair->writer = std::move(writer).value();
  pair->sent = sample;
}

template <typename T>
void SendAndExpectEcho(Pair<T>* pair) {
  SCOPED_TRACE(dds::TopicTraits<T>::kName);
  const bool best_effort = dds::TopicTraits<T>::kKind == dds::TopicKind::kStatus;
  ASSERT_TRUE(pair->writer->WaitForReaders(1, 20s).ok());
  T got;
  Status received = DeadlineExceeded("not yet");
  // best-effort samples may be dropped before discovery settles: resend until one arrives
  for (int attempt = 0; attempt < (best_effort ? 50 : 1) && !received.ok(); ++attempt) {
    ASSERT_TRUE(pair->writer->Write(pair->sent).ok());
    received = pair->reader->TakeWithin(best_effort ? 200ms : 20s, &got);
  }
  ASSERT_TRUE(received.ok()) << received.ToString();
  EXPECT_TRUE(got == pair->sent);
}

TEST(DdsRoundTripTest, EveryTypeCrossesTwoProcessesAndBack) {
  const int out_domain = testing::UniqueDomainId();
  const int back_domain = out_domain + 1;
  auto out = MakeParticipant(out_domain);
  auto back = MakeParticipant(back_domain);
  ASSERT_NE(out, nullptr);
  ASSERT_NE(back, nullptr);

  dds::PerMessageType<Pair> pairs;  // one of every message type
  std::apply([&](auto&... pair) { (Open(out.get(), back.get(), &pair), ...); }, pairs);
  auto peer =
      StartProcess({testing::BuiltProgram("tests/dds_peer"), "echo", std::to_string(out_domain),
                    std::to_string(back_domain), testing::UniquePartition()});
  ASSERT_TRUE(peer.has_value());

  std::apply([](auto&... pair) { (SendAndExpectEcho(&pair), ...); }, pairs);
  EXPECT_EQ(peer->Wait(30s), std::optional<int>(0));
}

// A reader that joins after three versions were published gets only the newest one.
TEST(DdsRoundTripTest, LateJoinerGetsLatestPolicyWeights) {
  const int domain = testing::UniqueDomainId() + 2;
  auto participant = MakeParticipant(domain);
  ASSERT_NE(participant, nullptr);
  auto writer = dds::Writer<msg::PolicyWeights>::Create(participant.get());
  ASSERT_TRUE(writer.ok());
  for (uint64_t v = 1; v <= 3; ++v) {
    ASSERT_TRUE((*writer)->Write(testing::SamplePolicyWeights(v, 1000 * v)).ok());
  }
  // the reader's process starts only now
  const std::string out_file = ::testing::TempDir() + "/latest_" + std::to_string(getpid());
  auto peer =
      StartProcess({"/bin/sh", "-c",
                    testing::BuiltProgram("tests/dds_peer") + " latest " + std::to_string(domain) +
                        " " + testing::UniquePartition() + " > " + out_file});
  ASSERT_TRUE(peer.has_value());
  ASSERT_EQ(peer->Wait(60s), std::optional<int>(0));
  FILE* f = std::fopen(out_file.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[128];
  std::vector<std::string> lines;
  while (std::fgets(line, sizeof(line), f) != nullptr) lines.emplace_back(line);
  std::fclose(f);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "3 3000\n");
}

// Endpoints in different partitions of one domain never match: runs can share a domain.
TEST(DdsRoundTripTest, PartitionsIsolateRunsOnOneDomain) {
  const int domain = testing::UniqueDomainId() + 4;
  dds::ParticipantOptions a_options, b_options;
  a_options.domain_id = b_options.domain_id = domain;
  a_options.partition = testing::UniquePartition() + "-a";
  b_options.partition = testing::UniquePartition() + "-b";
  auto a = std::move(dds::Participant::Create(a_options)).value();
  auto b = std::move(dds::Participant::Create(b_options)).value();
  auto c = std::move(dds::Participant::Create(a_options)).value();
  auto writer = std::move(dds::Writer<msg::SampleRequest>::Create(a.get())).value();
  auto other = std::move(dds::Reader<msg::SampleRequest>::Create(b.get())).value();
  auto same = std::move(dds::Reader<msg::SampleRequest>::Create(c.get())).value();
  ASSERT_TRUE(writer->WaitForReaders(1, 20s).ok());  // the same-partition reader
  ASSERT_TRUE(writer->Write(testing::SampleSampleRequest(1)).ok());
  msg::SampleRequest got;
  EXPECT_TRUE(same->TakeWithin(10s, &got).ok());
  EXPECT_FALSE(other->TakeWithin(1s, &got).ok());
  EXPECT_EQ(writer->Matched(), 1);
}

}  // namespace
}  // namespace clrvis

namespace clrvis {
namespace {

// Loopback-only participants find each other by unicast to this host's participant ports: a
// domain shared by many (two runs on one host, each with its launcher, nodes and 8 actors) still
// matches two participants that came after the sixteenth.
// A loopback-only participant's options on this test's partition and a domain of its own.
dds::ParticipantOptions LoopbackOnly(int domain_offset) {
  dds::ParticipantOptions o;
  o.domain_id = testing::UniqueDomainId() + domain_offset;
  o.partition = testing::UniquePartition();
  o.loopback_only = true;
  return o;
}

TEST(DdsRoundTripTest, ALoopbackOnlyDomainHoldsMoreThanSixteenParticipants) {
  dds::ParticipantOptions o = LoopbackOnly(6);
  std::vector<std::unique_ptr<dds::Participant>> participants;
  for (int k = 0; k < 24; ++k) {
    o.name = "p" + std::to_string(k);
    participants.push_back(std::move(dds::Participant::Create(o)).value());
  }
  // both past the sixteenth: neither is in the other's first announcements' ports 0..15
  auto writer = std::move(dds::Writer<msg::SampleRequest>::Create(participants[20].get())).value();
  auto reader =
      std::move(dds::Reader<msg::SampleRequest>::Create(participants.back().get())).value();
  ASSERT_TRUE(writer->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE(writer->Write(testing::SampleSampleRequest(4)).ok());
  msg::SampleRequest got;
  ASSERT_TRUE(reader->TakeWithin(30s, &got).ok());
  EXPECT_EQ(got.round(), 4u);
}

// NodeStatus is keyed by node id: a reader keeps the latest status of every node, however
// many there are (Fast DDS's default holds 10 instances: a run of 16 actors had 9 of them
// never heard by its learner, which waited for them until its actors_wait_s).
TEST(DdsRoundTripTest, AStatusReaderHearsEveryNodeOfARunOfManyActors) {
  dds::ParticipantOptions o = LoopbackOnly(7);
  o.name = "statuses";
  auto participant = std::move(dds::Participant::Create(o)).value();
  auto writer = std::move(dds::Writer<msg::NodeStatus>::Create(participant.get())).value();
  auto reader = std::move(dds::Reader<msg::NodeStatus>::Create(participant.get())).value();
  ASSERT_TRUE(writer->WaitForReaders(1, 30s).ok());
  constexpr int kNodes = 200;
  for (int k = 0; k < kNodes; ++k) {
    msg::NodeStatus s = testing::SampleNodeStatus(1);
    s.node_id("actor-" + std::to_string(k));
    ASSERT_TRUE(writer->Write(s).ok());
  }
  std::set<std::string> heard;
  msg::NodeStatus got;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (heard.size() < kNodes && std::chrono::steady_clock::now() < deadline) {
    if (reader->TakeWithin(1s, &got).ok()) heard.insert(got.node_id());
  }
  EXPECT_EQ(heard.size(), static_cast<size_t>(kNodes));
}

}  // namespace
}  // namespace clrvis
