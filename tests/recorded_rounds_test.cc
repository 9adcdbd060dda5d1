// A run's own recorder (`clrvis record --run-id`) misses no frame of any round when the run asks
// for it among its frame readers (learner.frame_readers 4: the actors wait for it too), however
// late it joins: the committed captures' config and bench/record_rounds.sh record that way.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/dds/captured_rounds.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

TEST(RecordedRoundsTest, ARunsOwnRecorderMissesNoFrameOfAnyRound) {
  char pattern[] = "/tmp/clrvis-recorded-rounds-XXXXXX";
  const std::string dir = ::mkdtemp(pattern);
  const std::string domain = std::to_string(testing::UniqueDomainId());
  const std::string partition = testing::UniquePartition();
  // the committed captures' run: two rounds of 120 states, frame_readers 4
  const std::string config = std::string(CLRVIS_SOURCE_DIR) + "/tests/data/captures/reacher.yaml";
  auto run = testing::StartClrvis("run " + config + " --out " + dir + "/run --domain " + domain +
                                      " --partition " + partition + " --status-every 5",
                                  dir + "/run.log");
  ASSERT_TRUE(run);
  // the recorder joins once the run has its id: the actors wait for it
  const std::string run_id = testing::RunIdOf(dir + "/run");
  ASSERT_FALSE(run_id.empty()) << ReadFile(dir + "/run.log");
  auto recorder = testing::StartClrvis(
      "record --out " + dir + "/rounds.mcap --domain " + domain + " --partition " + partition +
          " --run-id " + run_id +
          " --topics clrvis/SampleRequest,clrvis/LabelFrame,clrvis/RewardModelWeights",
      dir + "/record.log");
  ASSERT_TRUE(recorder);
  ASSERT_EQ(run->Wait(300s), std::optional<int>(0)) << ReadFile(dir + "/run.log");
  recorder->Signal(SIGINT);
  ASSERT_EQ(recorder->Wait(60s), std::optional<int>(0)) << ReadFile(dir + "/record.log");

  auto captured = dds::ReadCapturedRun(dir + "/rounds.mcap");
  ASSERT_TRUE(captured.ok()) << captured.status().ToString();
  ASSERT_EQ(captured->rounds.size(), 2u);
  for (const auto& [round, r] : captured->rounds) {
    ASSERT_TRUE(r.request) << round;
    EXPECT_EQ(r.frames.size(), r.request->states_wanted()) << "round " << round;
  }
  if (!HasFailure()) std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace clrvis
