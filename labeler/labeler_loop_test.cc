// LabelerLoop without DDS or HTTP, on a manual clock: a map answered once its frames are in, a
// repeated or older one dropped, a malformed map or frame counted and never applied; a map
// missing frames waits labeler.frame_timeout_s, then is answered with the rest and the report
// says so; DRLHP's comparisons (no positions needed, labels from the oracle), as many as the
// map's round is given on its schedule; a round its schedule gives none is the loop's failure;
// a person's map shown and the wait for them reported.
#include "labeler/labeler_loop.h"

#include <gtest/gtest.h>

#include <cmath>

namespace clrvis {
namespace {

struct Sent : LabelerOutputs {
  Status SendRanking(const ClusterRanking& r) override {
    rankings.push_back(r);
    return Status::Ok();
  }
  Status SendComparisons(const ComparisonSet& s) override {
    comparisons.push_back(s);
    return Status::Ok();
  }
  Status ShowToPerson(uint32_t round, std::vector<HumanMapState> states) override {
    shown.emplace_back(round, states.size());
    return Status::Ok();
  }
  Status ShowPairsToPerson(uint32_t round, std::vector<std::pair<uint64_t, uint64_t>> pairs,
                           std::unordered_map<uint64_t, ComparedState> states) override {
    shown.emplace_back(round, states.size());
    shown_pairs = std::move(pairs);
    shown_states = std::move(states);
    return Status::Ok();
  }
  std::vector<ClusterRanking> rankings;
  std::vector<ComparisonSet> comparisons;
  std::vector<std::pair<uint32_t, size_t>> shown;
  std::vector<std::pair<uint64_t, uint64_t>> shown_pairs;
  std::unordered_map<uint64_t, ComparedState> shown_states;
};

LabelFrame Frame(uint32_t round, uint64_t id) {
  LabelFrame f;
  f.round = round;
  f.state_id = id;
  f.state.assign(11, 0.01f * static_cast<float>(id));  // Reacher's observation size
  // by the state's group on the map (Map: k % 8), a little apart within it
  f.oracle_reward = -0.1 * static_cast<double>(id % 8) - 0.0001 * static_cast<double>(id % 100);
  return f;
}

// `n` states of round `round` on a map: ids round*1000 + k, in 8 groups (k % 8) apart along x
StateMap Map(uint32_t round, int n, bool positions = true) {
  StateMap m;
  m.round = round;
  for (int k = 0; k < n; ++k) {
    const uint64_t id = round * 1000u + static_cast<uint64_t>(k);
    m.state_ids.push_back(id);
    if (positions) {
      m.xy.push_back(static_cast<float>(k % 8) * 10.f + 0.001f * static_cast<float>(k));
      m.xy.push_back(0.1f * static_cast<float>((k / 8) % 5));
    }
  }
  return m;
}

class LabelerLoopTest : public ::testing::Test {
 protected:
  std::unique_ptr<LabelerLoop> Make(LabelerKind kind) {
    LabelerLoopOptions o;
    o.config.kind = kind;
    o.config.frame_timeout_s = 30;
    o.config.simulated_human.num_clusters = 8;  // the maps' 8 groups
    o.config.simulated_human.ranked_clusters = 4;
    o.env = "reacher";
    return std::move(LabelerLoop::Create(o, &clock_)).value();
  }
  void FramesOf(LabelerLoop* loop, const StateMap& map, size_t skip_last = 0) {
    for (size_t k = 0; k + skip_last < map.state_ids.size(); ++k) {
      loop->OnFrame(Frame(map.round, map.state_ids[k]));
    }
  }

  ManualClock clock_;
  Sent sent_;
  PersonProgress progress_;
};

TEST_F(LabelerLoopTest, AnswersAMapOnceItsFramesAreInAndEachRoundOnce) {
  auto loop = Make(LabelerKind::kSimulated);
  const StateMap map = Map(0, 200);
  loop->OnMap(map);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_TRUE(sent_.rankings.empty());  // no frames yet
  EXPECT_NE(loop->Report().detail.find("round 0's map: waiting for 200 of its 200 frames"),
            std::string::npos)
      << loop->Report().detail;
  FramesOf(loop.get(), map);
  const Status answered = loop->Tick(&sent_);
  ASSERT_TRUE(answered.ok()) << answered.ToString();
  ASSERT_EQ(sent_.rankings.size(), 1u);
  EXPECT_EQ(sent_.rankings[0].round, 0u);
  EXPECT_GT(sent_.rankings[0].human_seconds, 0);
  ASSERT_TRUE(loop->last_ranking().has_value());
  loop->OnMap(map);  // repeated
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_EQ(sent_.rankings.size(), 1u);
  EXPECT_EQ(loop->answered(), 1);
  const NodeReport r = loop->Report();
  EXPECT_EQ(r.health, Health::kOk);
  EXPECT_EQ(r.detail, "round 0 answered; waiting for the next map");
}

TEST_F(LabelerLoopTest, MalformedMapsAndFramesAreCountedAndNeverApplied) {
  auto loop = Make(LabelerKind::kSimulated);
  StateMap no_states;
  loop->OnMap(no_states);
  StateMap short_xy = Map(0, 10);
  short_xy.xy.pop_back();
  loop->OnMap(short_xy);
  loop->OnMap(Map(0, 10, /*positions=*/false));  // positions are needed but for DRLHP
  LabelFrame wrong_size = Frame(0, 1);
  wrong_size.state.resize(5);
  LabelFrame nan = Frame(0, 2);
  nan.oracle_reward = std::nan("");
  loop->OnFrame(wrong_size);
  loop->OnFrame(nan);
  const NodeReport r = loop->Report();
  EXPECT_EQ(*r.Counter("malformed_maps"), 3u);
  EXPECT_EQ(*r.Counter("malformed_frames"), 2u);
  EXPECT_EQ(*r.Counter("known_frames"), 0u);
  EXPECT_EQ(r.detail, "waiting for the first map");
}

TEST_F(LabelerLoopTest, AMapMissingFramesWaitsItsTimeoutThenGoesOnAndSaysSo) {
  auto loop = Make(LabelerKind::kSimulated);
  const StateMap map = Map(0, 200);
  FramesOf(loop.get(), map, /*skip_last=*/20);
  loop->OnMap(map);
  clock_.Advance(6);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_TRUE(sent_.rankings.empty());
  EXPECT_EQ(loop->Report().health, Health::kDegraded);  // waiting over 5 s
  clock_.Advance(25);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  ASSERT_EQ(sent_.rankings.size(), 1u);
  NodeReport r = loop->Report();
  EXPECT_EQ(r.health, Health::kDegraded);
  EXPECT_NE(r.detail.find("round 0 was labelled without 20 of its 200 frames"), std::string::npos)
      << r.detail;
  // a whole round clears it; the rewards of rounds before it are forgotten
  const StateMap next = Map(1, 200);
  FramesOf(loop.get(), next);
  loop->OnMap(next);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  r = loop->Report();
  EXPECT_EQ(r.health, Health::kOk);
  EXPECT_EQ(*r.Counter("known_frames"), 200u);
}

// A map none of whose frames came (the labeler's discovery of the actors had not finished):
// nothing is answered, the node does not stop, and the round's map asked again is answered.
TEST_F(LabelerLoopTest, AMapWithoutItsFramesWaitsForTheRoundToBeAskedAgain) {
  auto loop = Make(LabelerKind::kSimulated);
  const StateMap map = Map(0, 200);
  loop->OnMap(map);
  clock_.Advance(31);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_TRUE(sent_.rankings.empty());
  EXPECT_TRUE(loop->failure().ok());
  NodeReport r = loop->Report();
  EXPECT_EQ(r.health, Health::kDegraded);
  EXPECT_NE(r.detail.find("round 0's map came with 0 of its 200 frames: not labelled"),
            std::string::npos)
      << r.detail;
  FramesOf(loop.get(), map);  // asked again: its frames come this time
  loop->OnMap(map);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_EQ(sent_.rankings.size(), 1u);
  EXPECT_EQ(loop->Report().health, Health::kOk);
}

TEST_F(LabelerLoopTest, DrlhpComparesTheMapsStatesWithoutPositions) {
  auto loop = Make(LabelerKind::kDrlhp);
  const StateMap map = Map(0, 100, /*positions=*/false);
  FramesOf(loop.get(), map);
  loop->OnMap(map);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  ASSERT_EQ(sent_.comparisons.size(), 1u);
  // the equal-time budget: 45 s a round at 3 s a comparison
  const ComparisonSet& set = sent_.comparisons[0];
  ASSERT_TRUE(set.Validate().ok()) << set.Validate().ToString();
  EXPECT_EQ(set.pairs.size(), 15u);
  EXPECT_DOUBLE_EQ(set.human_seconds, 45.0);
  for (const auto& p : set.pairs) {  // each label from the oracle rewards of its two frames
    const double diff = Frame(0, p.first).oracle_reward - Frame(0, p.second).oracle_reward;
    EXPECT_EQ(p.preference, diff > 0 ? 1.f : 0.f);
  }
  EXPECT_TRUE(sent_.rankings.empty());
}

// By disagreement: round 0 (no reward model yet) draws uniformly; a later map waits for the
// reward model it names, answers with it (every pair has a state the members dispute), and one
// that never comes is the loop's failure after labeler.frame_timeout_s.
TEST_F(LabelerLoopTest, DrlhpByDisagreementWaitsForTheMapsRewardModel) {
  LabelerLoopOptions o;
  o.config.kind = LabelerKind::kDrlhp;
  o.config.frame_timeout_s = 30;
  o.config.drlhp.query_selection = QuerySelection::kDisagreement;
  o.env = "reacher";
  auto loop = std::move(LabelerLoop::Create(o, &clock_)).value();
  StateMap first = Map(0, 100, /*positions=*/false);
  FramesOf(loop.get(), first);
  loop->OnMap(first);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  ASSERT_EQ(sent_.comparisons.size(), 1u);  // round 0: no model, uniform
  // a linear reward model of Reacher's 11 inputs, its members disagreeing on the sign of the
  // states' common value above 0.5 (ids k >= 50 of round 1: Frame's state is 0.01 * id)
  RewardNetWeights w;
  w.version = 2;
  w.spec = {11, {}, 1, nn::Activation::kRelu};
  w.input_mean.assign(11, 0.0);
  w.input_std.assign(11, 1.0);
  w.params.assign(12, 0.f);
  w.params[0] = 1.f;
  w.member_params = w.params;
  w.member_params[0] = -1.f;
  StateMap second = Map(1, 100, /*positions=*/false);
  second.reward_model_version = 2;
  FramesOf(loop.get(), second);
  loop->OnMap(second);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_EQ(sent_.comparisons.size(), 1u);  // waits for v2
  EXPECT_NE(loop->Report().detail.find("waiting for reward model v2"), std::string::npos)
      << loop->Report().detail;
  RewardNetWeights old = w;
  old.version = 1;
  loop->OnRewardModel(old);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_EQ(sent_.comparisons.size(), 1u);  // another version: still waiting
  RewardNetWeights wrong = w;
  wrong.version = 3;
  wrong.spec.input = 4;
  loop->OnRewardModel(wrong);  // not Reacher's size: dropped
  loop->OnRewardModel(w);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  ASSERT_EQ(sent_.comparisons.size(), 2u);
  // the members' rewards differ by 2 * 0.01 * id: the most disputed pairs have far-apart
  // preferences, i.e. a large id on one side
  for (const auto& p : sent_.comparisons[1].pairs) {
    EXPECT_GT(std::max(p.first % 1000, p.second % 1000), 20u) << p.first << " " << p.second;
  }
  EXPECT_EQ(loop->Report().Counter("dropped_reward_models"), std::optional<uint64_t>(1));
  // round 2 names v4, which never comes
  StateMap third = Map(2, 100, /*positions=*/false);
  third.reward_model_version = 4;
  FramesOf(loop.get(), third);
  loop->OnMap(third);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  clock_.Advance(31);
  const Status failed = loop->Tick(&sent_);
  EXPECT_FALSE(failed.ok());
  EXPECT_NE(failed.message().find("reward model v4, which did not come"), std::string::npos)
      << failed.ToString();
}

// A person comparing is shown the pairs DRLHP's own labeler asks of the same map, with the
// frames and observations of the states they name (and no reward)
TEST_F(LabelerLoopTest, APersonComparesThePairsDrlhpWouldAsk) {
  auto drlhp = Make(LabelerKind::kDrlhp);
  LabelerLoopOptions o;
  o.config.kind = LabelerKind::kHuman;
  o.config.human.task = HumanTask::kCompare;
  o.config.frame_timeout_s = 30;
  o.env = "reacher";
  auto person = std::move(LabelerLoop::Create(o, &clock_)).value();
  const StateMap map = Map(0, 100, /*positions=*/false);
  for (LabelerLoop* loop : {drlhp.get(), person.get()}) {
    for (uint64_t id : map.state_ids) {
      LabelFrame f = Frame(0, id);
      f.image_png = {0x89, 'P', 'N', 'G', static_cast<uint8_t>(id)};
      loop->OnFrame(f);
    }
    loop->OnMap(map);  // no positions: fine for both
    ASSERT_TRUE(loop->Tick(&sent_).ok());
  }
  ASSERT_EQ(sent_.comparisons.size(), 1u);   // DRLHP's own, labelled from the oracle
  ASSERT_EQ(sent_.shown_pairs.size(), 15u);  // the person's: the same equal-time budget
  for (size_t k = 0; k < 15; ++k) {
    EXPECT_EQ(sent_.shown_pairs[k].first, sent_.comparisons[0].pairs[k].first) << k;
    EXPECT_EQ(sent_.shown_pairs[k].second, sent_.comparisons[0].pairs[k].second) << k;
    for (uint64_t id : {sent_.shown_pairs[k].first, sent_.shown_pairs[k].second}) {
      ASSERT_EQ(sent_.shown_states.count(id), 1u);
      EXPECT_EQ(sent_.shown_states.at(id).png.back(), static_cast<uint8_t>(id));
      EXPECT_EQ(sent_.shown_states.at(id).state, Frame(0, id).state);
    }
  }
  EXPECT_NE(person->Report(&progress_).detail.find("on the page: waiting for a person"),
            std::string::npos)
      << person->Report(&progress_).detail;
}

// On DRLHP's schedule the count is the map's round's: a labeler that first sees round 3 (started
// again for a resumed run) gives round 3's share, not the initial reward model's.
TEST_F(LabelerLoopTest, DrlhpScheduleCountsFollowTheMapsRound) {
  LabelerLoopOptions o;
  o.config.kind = LabelerKind::kDrlhp;
  o.config.drlhp.mode = DrlhpMode::kSchedule;
  o.config.drlhp.schedule.total = 100;
  o.config.drlhp.schedule.rounds = 7;
  o.env = "reacher";
  auto loop = std::move(LabelerLoop::Create(o, &clock_)).value();
  const StateMap map = Map(3, 100, /*positions=*/false);
  FramesOf(loop.get(), map);
  loop->OnMap(map);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  ASSERT_EQ(sent_.comparisons.size(), 1u);
  EXPECT_EQ(sent_.comparisons[0].round, 3u);
  EXPECT_EQ(sent_.comparisons[0].pairs.size(), 11u);  // 25, 14, 13, 11, 10, 10, 9, 8 by round
}

TEST_F(LabelerLoopTest, ARoundThatCannotBeLabelledIsTheLoopsFailure) {
  // DRLHP on its schedule (8 rounds after the initial one): a map of round 20 gets no
  // comparisons, and the learner would wait for them
  LabelerLoopOptions o;
  o.config.kind = LabelerKind::kDrlhp;
  o.config.drlhp.mode = DrlhpMode::kSchedule;
  o.env = "reacher";
  auto loop = std::move(LabelerLoop::Create(o, &clock_)).value();
  const StateMap map = Map(20, 50, /*positions=*/false);
  FramesOf(loop.get(), map);
  loop->OnMap(map);
  const Status s = loop->Tick(&sent_);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("round 20 cannot be labelled: the DRLHP schedule gives round 20 no "
                             "comparisons"),
            std::string::npos)
      << s.message();
  EXPECT_TRUE(sent_.comparisons.empty());
  EXPECT_EQ(loop->Report().health, Health::kDegraded);
  EXPECT_FALSE(loop->Tick(&sent_).ok());  // and stays so
  // a failure from outside (a person's ranking not logged) is reported alike
  auto other = Make(LabelerKind::kSimulated);
  other->Fail(IoError("disk full"));
  EXPECT_FALSE(other->Tick(&sent_).ok());
  EXPECT_EQ(other->Report().detail, "disk full");
}

TEST_F(LabelerLoopTest, APersonsMapIsShownAndTheWaitForThemReported) {
  auto loop = Make(LabelerKind::kHuman);
  const StateMap map = Map(0, 50);
  FramesOf(loop.get(), map);
  loop->OnMap(map);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  ASSERT_EQ(sent_.shown.size(), 1u);
  EXPECT_EQ(sent_.shown[0], (std::pair<uint32_t, size_t>{0, 50}));
  clock_.Advance(42);
  PersonProgress person;
  person.page_port = 8123;
  NodeReport r = loop->Report(&person);
  // the launcher says the page's address from these (deploy/run/page_announcer.h)
  EXPECT_EQ(r.Counter(kPagePortCounter), 8123u);
  EXPECT_EQ(r.Counter(kPageRoundCounter), 0u);
  EXPECT_NE(r.detail.find("round 0 is on the page: waiting for a person since"), std::string::npos)
      << r.detail;
  EXPECT_EQ(*r.Counter("waiting_for_person_s"), 42u);
  person.ranked_round = 0;
  person.rankings_logged = 1;
  r = loop->Report(&person);
  EXPECT_EQ(r.detail, "round 0 answered; waiting for the next map");
  EXPECT_EQ(*r.Counter("rankings_logged"), 1u);
}

}  // namespace
}  // namespace clrvis
