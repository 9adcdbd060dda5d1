// Whole runs with DDS Security, as a user makes them: `clrvis security init`, a config whose
// `security: {keystore: keys}` is relative to it, `clrvis run`. A stranger without security and
// another CA's replayer (it may publish every topic, with its own CA) publish the hostile
// samples of tests/support/hostile.h into the run's domain and partition for the whole run:
// none of their writers ever matches a reader of the run; the keystore's own replayer can make
// no writer there (capture partitions only); and a certificate in the wrong hands (another
// actor host's of the keystore) sending the learner's "stopping", a fake actor and well-formed
// frames of the round's states is refused by role and by actor id. The run, whose nodes have
// permissions for its partition only (--permissions-ca), computes the same bytes as an
// undisturbed one. A secure run is recorded by `clrvis record --keystore` (and not at all
// by a recorder without one), and `clrvis replay --keystore` publishes the capture to the
// keystore's readers only.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <fstream>
#include <map>
#include <thread>

#include "core/dds/roles.h"
#include "core/mcap/mcap.h"
#include "deploy/run/run_compare.h"
#include "tests/support/hostile.h"
#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::CounterOf;
using testing::ReadFile;

class SecureRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/secure_run_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
    // each keystore with a recorder and a replayer, made on request
    for (const char* keys : {"keys", "other"}) {
      const std::string dir = base_ + "/" + keys;
      for (const std::string& command :
           {"security init " + dir, "security add " + dir + " recorder --role recorder",
            "security add " + dir + " replayer --role replayer",
            "security add " + dir + " actor-host3 --role actor"}) {
        auto made = testing::StartClrvis(command, Log("init"));
        ASSERT_TRUE(made.has_value());
        ASSERT_EQ(made->Wait(60s), std::optional<int>(0)) << ReadFile(Log("init"));
      }
    }
    testing::ShortRun run;
    run.domain = domain_;
    std::ofstream(base_ + "/config.yaml")
        << testing::ShortRunConfig(run) << "security: {keystore: keys}\n";
    // a run long enough for a recorder to recover a handshake that stalled (below)
    run.interval *= 4;
    std::ofstream(base_ + "/long.yaml")
        << testing::ShortRunConfig(run) << "security: {keystore: keys}\n";
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + base_).c_str());
  }

  std::string Log(const std::string& name) const { return base_ + "/" + name + ".log"; }
  std::string Dir(const std::string& name) const { return base_ + "/" + name; }
  std::string Partition(const std::string& name) const { return partition_ + "-" + name; }
  // where a capture is replayed under DDS Security (core/dds/roles.h)
  std::string CapturePartition(const std::string& name) const {
    return dds::kCapturePartitionPrefix + Partition(name);
  }
  ChildProcess Clrvis(const std::string& args, const std::string& name) {
    auto p = testing::StartClrvis(args, Log(name));
    EXPECT_TRUE(p.has_value());
    return std::move(*p);
  }
  ChildProcess StartRun(const std::string& name, const std::string& extra = "",
                        const std::string& config = "config.yaml") {
    return Clrvis("run " + base_ + "/" + config + " --out " + Dir(name) + " --partition " +
                      Partition(name) + " --status-every 2" + extra,
                  name);
  }
  dds::ParticipantOptions Options(const std::string& partition, int domain,
                                  const std::string& keystore = "",
                                  const std::string& identity = "") const {
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.partition = partition;
    o.name = "stranger";
    o.loopback_only = true;  // as the run's nodes: over loopback and shared memory
    o.keystore = keystore;
    o.identity = identity;
    return o;
  }
  NodeReport Status(const std::string& run, const std::string& node) {
    return testing::StatusFile(Dir(run) + "/logs/" + node + ".status.json");
  }

  std::string base_;
  const int domain_ = testing::UniqueDomainId() + 40;
  const std::string partition_ = testing::UniquePartition();
};

TEST_F(SecureRunTest, StrangersWithoutTheCaCannotTouchASecureRun) {
  ChildProcess a = StartRun("a");
  ASSERT_EQ(a.Wait(300s), std::optional<int>(0)) << ReadFile(Log("a"));
  EXPECT_NE(ReadFile(Log("a")).find("DDS Security: keystore " + base_ + "/keys"), std::string::npos)
      << ReadFile(Log("a"));

  // run b with permissions for its partition only, signed by the permissions CA at its launch
  ChildProcess b = StartRun("b", " --permissions-ca " + base_ + "/keys.ca");
  std::vector<std::unique_ptr<testing::HostileStranger>> strangers;
  strangers.push_back(testing::HostileStranger::Create(Options(Partition("b"), domain_)));
  strangers.push_back(testing::HostileStranger::Create(
      Options(Partition("b"), domain_, base_ + "/other", "replayer")));  // another CA's
  // a certificate in the wrong hands: another actor host's of the run's own keystore, which
  // may publish what an actor may (statuses, frames) in any partition
  strangers.push_back(testing::HostileStranger::Create(
      Options(Partition("b"), domain_, base_ + "/keys", "actor-host3")));
  ASSERT_TRUE(strangers[0] && strangers[1] && strangers[2]);
  EXPECT_EQ(strangers[2]->writers_made(), 2);   // NodeStatus and LabelFrame
  strangers[2]->MakeFramesWellFormed(11, 100);  // Reacher's observation, the run's frames
  // the run's own keystore's replayer may publish in capture partitions only: in the run's,
  // Fast DDS lets it make no writer
  auto replayer = testing::HostileStranger::Create(
      Options(Partition("b"), domain_, base_ + "/keys", "replayer"));
  ASSERT_TRUE(replayer);
  EXPECT_EQ(replayer->writers_made(), 0);
  // and `clrvis replay` says why, before it tries
  ChildProcess replay =
      Clrvis("replay " + std::string(CLRVIS_SOURCE_DIR) + "/tests/data/captures/round.mcap" +
                 " --as-fast-as-possible --keystore " + base_ + "/keys --loopback-only --domain " +
                 std::to_string(domain_) + " --partition " + Partition("b"),
             "replay-into-b");
  EXPECT_EQ(replay.Wait(60s), std::optional<int>(2)) << ReadFile(Log("replay-into-b"));
  EXPECT_NE(ReadFile(Log("replay-into-b")).find("capture partition"), std::string::npos)
      << ReadFile(Log("replay-into-b"));
  ASSERT_EQ(testing::PublishUntilExit(strangers, &b, 300s), std::optional<int>(0))
      << ReadFile(Log("b"));
  EXPECT_GT(strangers[0]->published(), 20);
  EXPECT_EQ(strangers[0]->max_matched(), 0);
  EXPECT_EQ(strangers[1]->max_matched(), 0);
  EXPECT_NE(ReadFile(Log("b")).find("permissions for this partition only"), std::string::npos)
      << ReadFile(Log("b"));
  for (const char* identity : {"launcher", "learner", "embedder", "labeler", "actor"}) {
    const std::string file = Dir("b") + "/permissions/" + identity + ".p7s";
    struct stat st {};
    ASSERT_EQ(::stat(file.c_str(), &st), 0) << file;
    EXPECT_EQ(st.st_mode & 0777, 0600u) << file;
  }

  std::vector<std::string> compared;
  const auto d = cli::FirstDifference(Dir("a"), Dir("b"), &compared);
  EXPECT_FALSE(d.has_value()) << d->Describe();
  EXPECT_EQ(compared.size(), 7u);  // curve, metrics, dataset, both checkpoints, both maps
  const NodeReport learner = Status("b", "learner");
  for (const char* c :
       {"stale_chunks", "malformed_chunks", "malformed_frames", "malformed_feedback"}) {
    EXPECT_EQ(CounterOf(learner, c), 0) << c;
  }
  // Stale frames come of a recovery only: the strangers' handshakes load the machine, a node's
  // own handshake may then not finish within dds.discovery_deadline_s (the node restarts its
  // participant) or the round's feedback not come within its deadline; either way the learner
  // asks the round's states again (reasked_rounds) and the actors' second copies that arrive
  // after the round's feedback are stale: at most a round's states each. The bytes above are
  // the same either way.
  const testing::ShortRun shape;
  EXPECT_LE(CounterOf(learner, "stale_frames"),
            CounterOf(learner, "reasked_rounds") * shape.states);
  EXPECT_EQ(CounterOf(learner, "finished"), 1);
  // ... and were refused: when and how many of the wrong-hands actor's samples arrived depends
  // on its handshakes (what the bytes above must not), so their counts are said, not asserted
  // (with the embedder's and labeler's check of a frame's certificate off, its frames change
  // the run's bytes: measured, see core/frame_gate.h)
  std::printf(
      "wrong-hands actor: learner foreign_samples %lld impersonations %lld; embedder "
      "held_frames %lld; labeler held_frames %lld\n",
      static_cast<long long>(CounterOf(learner, "foreign_samples")),
      static_cast<long long>(CounterOf(learner, "impersonations")),
      static_cast<long long>(CounterOf(Status("b", "embedder"), "held_frames")),
      static_cast<long long>(CounterOf(Status("b", "labeler"), "held_frames")));
}

std::map<std::string, int> MessagesPerTopic(const std::string& capture) {
  std::map<std::string, int> count;
  auto reader = mcap::McapReader::Open(capture);
  EXPECT_TRUE(reader.ok()) << reader.status().ToString();
  if (!reader.ok()) return count;
  const auto channels = (*reader)->channels();
  EXPECT_TRUE((*reader)
                  ->ReadMessages([&](const mcap::Message& m) {
                    ++count[channels.at(m.channel_id).topic];
                    return true;
                  })
                  .ok());
  return count;
}

TEST_F(SecureRunTest, ASecureRunIsRecordedWithTheKeystoreAndReplayedToItsReadersOnly) {
  const std::string joined =
      " --loopback-only --domain " + std::to_string(domain_) + " --partition " + Partition("c");
  // The recorder's handshake with a node may stall on a loaded machine (seen: none with the
  // learner in a 7 s run); its discovery recovers (core/dds/recorder.h) after
  // dds.discovery_deadline_s, here 4 s, well inside the run's half minute or more.
  std::ofstream(base_ + "/recorder.yaml") << "dds: {discovery_deadline_s: 4}\n";
  ChildProcess recorder = Clrvis("record --out " + base_ + "/c.mcap --keystore " + base_ +
                                     "/keys --config " + base_ + "/recorder.yaml" + joined,
                                 "record");
  ChildProcess eavesdropper =
      Clrvis("record --out " + base_ + "/eavesdropped.mcap" + joined, "eavesdrop");
  // both readers exist before the run's first sample (each says so once it made them)
  ASSERT_TRUE(testing::WaitForLog(Log("record"), "record: ")) << ReadFile(Log("record"));
  ASSERT_TRUE(testing::WaitForLog(Log("eavesdrop"), "record: ")) << ReadFile(Log("eavesdrop"));
  ChildProcess run = StartRun("c", "", "long.yaml");
  ASSERT_EQ(run.Wait(300s), std::optional<int>(0)) << ReadFile(Log("c"));
  recorder.Signal(SIGINT);
  eavesdropper.Signal(SIGINT);
  ASSERT_EQ(recorder.Wait(30s), std::optional<int>(0)) << ReadFile(Log("record"));
  ASSERT_EQ(eavesdropper.Wait(30s), std::optional<int>(0)) << ReadFile(Log("eavesdrop"));

  const auto recorded = MessagesPerTopic(base_ + "/c.mcap");
  for (const char* topic :
       {"clrvis/PolicyWeights", "clrvis/RewardModelWeights", "clrvis/RolloutChunk",
        "clrvis/SampleRequest", "clrvis/LabelFrame", "clrvis/StateMap", "clrvis/ClusterRanking"}) {
    EXPECT_GT(recorded.count(topic) ? recorded.at(topic) : 0, 0) << topic;
  }
  EXPECT_EQ(recorded.at("clrvis/ClusterRanking"), 2);  // one per round
  EXPECT_TRUE(MessagesPerTopic(base_ + "/eavesdropped.mcap").empty());

  // the capture replayed on another domain: the keystore's recorder (a tool) gets the
  // policies, the keystore's actor (a run's node) refuses them, a participant without security
  // never matches the replayer
  const int replay_domain = domain_ + 1;
  const std::string r = CapturePartition("r");
  auto secure = dds::Participant::Create(Options(r, replay_domain, base_ + "/keys", "recorder"));
  auto node = dds::Participant::Create(Options(r, replay_domain, base_ + "/keys", "actor"));
  auto open = dds::Participant::Create(Options(r, replay_domain));
  ASSERT_TRUE(secure.ok() && node.ok() && open.ok());
  auto policies = std::move(dds::Reader<msg::PolicyWeights>::Create(secure->get())).value();
  auto refused = std::move(dds::Reader<msg::PolicyWeights>::Create(node->get())).value();
  auto overheard = std::move(dds::Reader<msg::PolicyWeights>::Create(open->get())).value();
  ChildProcess replay = Clrvis("replay " + base_ +
                                   "/c.mcap --as-fast-as-possible --topics clrvis/PolicyWeights "
                                   "--wait-readers 2 --keystore " +
                                   base_ + "/keys --loopback-only --domain " +
                                   std::to_string(replay_domain) + " --partition " + r,
                               "replay");
  ASSERT_EQ(replay.Wait(120s), std::optional<int>(0)) << ReadFile(Log("replay"));
  msg::PolicyWeights w;
  ASSERT_TRUE(policies->TakeWithin(10s, &w).ok());  // keep-last 1: at least the last one
  EXPECT_GT(w.version(), 0u);
  // the node's reader is handed the replayed samples and refuses each (waited for, as they come)
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while ((*node)->foreign_samples() == 0 && std::chrono::steady_clock::now() < deadline) {
    EXPECT_FALSE(refused->TakeNext(&w)) << "a node took a replayed policy";
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_GT((*node)->foreign_samples(), 0u);
  EXPECT_FALSE(refused->TakeNext(&w));
  EXPECT_EQ(overheard->Matched(), 0);
  EXPECT_FALSE(overheard->TakeNext(&w));
}

}  // namespace
}  // namespace clrvis
