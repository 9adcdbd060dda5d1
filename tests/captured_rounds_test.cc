// The rounds of the committed capture of a two-round run (tests/data/captures/round.mcap), as
// the tools that study recorded rounds read them (core/dds/captured_rounds.h).
#include "core/dds/captured_rounds.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/sampling.h"

namespace clrvis {
namespace {

const std::string kCaptures = std::string(CLRVIS_SOURCE_DIR) + "/tests/data/captures/";

TEST(CapturedRoundsTest, EachRoundHasItsFramesMapAndRequest) {
  auto run = dds::ReadCapturedRun(kCaptures + "round.mcap");
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_EQ(run->rounds.size(), 2u);
  EXPECT_EQ(run->reward_models.size(), 2u);
  for (const auto& [round, r] : run->rounds) {
    EXPECT_EQ(r.round, round);
    ASSERT_TRUE(r.map && r.request) << round;
    EXPECT_EQ(r.frames.size(), r.request->states_wanted()) << round;
    EXPECT_EQ(r.map->state_ids().size(), r.frames.size()) << round;
    for (const auto& [id, frame] : r.frames) {
      EXPECT_EQ(PlaceOf(id).round, round);
      EXPECT_EQ(frame.state_id(), id);
    }
    // the reward model the round's map joins is there (none before the first fit)
    const uint64_t version = r.request->reward_model_version();
    if (version > 0) {
      EXPECT_EQ(run->reward_models.count(version), 1u) << round;
    }
  }
}

TEST(CapturedRoundsTest, AFileThatIsNoCaptureIsAnErrorNamingIt) {
  const std::string path = ::testing::TempDir() + "/not-a-capture.mcap";
  std::ofstream(path) << "not an MCAP file";
  auto run = dds::ReadCapturedRun(path);
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.status().ToString().find("not-a-capture.mcap"), std::string::npos)
      << run.status().ToString();
}

}  // namespace
}  // namespace clrvis
