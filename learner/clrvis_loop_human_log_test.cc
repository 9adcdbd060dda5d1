// The CLRVis loop resumed with the human labeler's log (core/ranking_log.h): a person's ranking
// the labeler logged but the learner never acknowledged is taken once the round's states are
// there again, with the states as the person saw them; one naming states that are not the
// round's is refused and stores nothing. (The whole path through `clrvis run`, the learner
// killed between the page's submit and its fit: tests/human_resume_test.cc.)
#include <nlohmann/json.hpp>

#include "learner/clrvis_loop_test_fixture.h"

namespace clrvis {
namespace {

class ClrvisLoopHumanLogTest : public ClrvisLoopTest {};

// A person's ranking the labeler logged but the learner never acknowledged is taken from the
// human labeler's log when the run resumes, once the round's states are there again, with the
// states as the person saw them: one the actors sampled differently is stored as logged.
TEST_F(ClrvisLoopHumanLogTest, AResumedRunTakesThePersonsLoggedRanking) {
  const std::vector<uint64_t> ids = {StateId(0, 0, 0), StateId(0, 0, 1), StateId(0, 0, 2)};
  std::vector<std::vector<float>> seen;
  for (uint64_t id : ids) seen.push_back(FrameOf(id, "actor-0").state);
  seen[2][0] += 0.25f;  // not what the actors send again
  nlohmann::json states = nlohmann::json::array();
  for (size_t k = 0; k < ids.size(); ++k) states.push_back({ids[k], seen[k]});
  std::system(("mkdir -p " + options_.run_dir).c_str());
  options_.human_log = options_.run_dir + "/human_rankings.jsonl";
  std::ofstream(options_.human_log)
      << R"({"round":0,"env":"reacher","labeler_id":"human-0","human_seconds":61,"clusters":[)"
      << "[" << ids[0] << "," << ids[1] << "],[" << ids[2] << "]],\"states\":" << states.dump()
      << "}\n";
  auto resumed = Make(/*resume=*/true);
  Hear(resumed.get(), {"actor-0"});
  Tick(resumed.get());
  ASSERT_EQ(out_.requests.size(), 1u);
  SendRound(resumed.get(), out_.requests.back());
  Tick(resumed.get());
  EXPECT_EQ(resumed->phase(), LoopPhase::kTraining);
  const ComparisonDataset& dataset = resumed->dataset();
  ASSERT_EQ(dataset.rankings().size(), 1u);
  EXPECT_EQ(dataset.rankings()[0].labeler_kind, "human");
  EXPECT_EQ(dataset.human_seconds(), 61);
  EXPECT_EQ(dataset.num_states(), static_cast<size_t>(options_.learner.states_per_round));
  for (size_t k = 0; k < ids.size(); ++k) {
    for (size_t i = 0; i < seen[k].size(); ++i) {
      EXPECT_EQ(dataset.State(ids[k])[i], static_cast<double>(seen[k][i])) << k << " " << i;
    }
  }
}

// A logged ranking that names a state that is not the round's is refused, and its states are
// not stored: the round waits for feedback as if the log had nothing.
TEST_F(ClrvisLoopHumanLogTest, ALoggedRankingOfStatesNotTheRoundsIsRefused) {
  const uint64_t stranger = StateId(7, 0, 0);
  const std::vector<uint64_t> ids = {StateId(0, 0, 0), stranger};
  nlohmann::json states = nlohmann::json::array();
  for (uint64_t id : ids) states.push_back({id, FrameOf(id, "actor-0").state});
  std::system(("mkdir -p " + options_.run_dir).c_str());
  options_.human_log = options_.run_dir + "/human_rankings.jsonl";
  std::ofstream(options_.human_log)
      << R"({"round":0,"human_seconds":61,"clusters":[[)" << ids[0] << "],[" << ids[1]
      << "]],\"states\":" << states.dump() << "}\n";
  auto resumed = Make(/*resume=*/true);
  Hear(resumed.get(), {"actor-0"});
  Tick(resumed.get());
  SendRound(resumed.get(), out_.requests.back());
  Tick(resumed.get());
  EXPECT_EQ(resumed->phase(), LoopPhase::kFeedback);
  EXPECT_TRUE(resumed->dataset().rankings().empty());
  EXPECT_FALSE(resumed->dataset().HasState(stranger));
  EXPECT_EQ(resumed->dataset().num_states(),
            static_cast<size_t>(options_.learner.states_per_round));
}

}  // namespace
}  // namespace clrvis
