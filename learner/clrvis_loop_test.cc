// The CLRVis loop (Algorithm 1) driven by plain inputs and a manual clock, without DDS: every
// transition of a run (waiting for the run's actors, asking for a round's sample slots, waiting
// for all the round's states and its feedback, fitting and publishing the reward model, dealing
// the rollout's slots to the actors, training PPO on chunks of exactly the published
// parameters placed by slot, ending a round, finishing), a lost actor's sample slots handed on,
// a stalled rollout asked again from where its slots got, stale and malformed inputs counted
// and dropped, and a resumed loop. Then the property the rest rests on, with a simulated world
// whose actors answer as the real ones do (frames and rows that are functions of their ids and
// slots alone): the run's files are the same bytes however the work is dealt, whichever actor
// dies, and wherever the learner is killed and resumed.
#include "learner/clrvis_loop.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <deque>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>

#include "core/random.h"

namespace clrvis {
namespace {

// What the loop published, in order.
class RecordingOutputs : public LoopOutputs {
 public:
  struct Policy {
    uint64_t version;
    RolloutOrder order;
  };
  Status PublishPolicy(const PolicySnapshot& policy, const RolloutOrder& order) override {
    policies.push_back({policy.version, order});
    return Status::Ok();
  }
  Status PublishRewardModel(const RewardNetWeights& weights) override {
    reward_models.push_back(weights);
    return Status::Ok();
  }
  Status RequestStates(const SampleRequest& request) override {
    requests.push_back(request);
    return Status::Ok();
  }
  std::vector<Policy> policies;
  std::vector<RewardNetWeights> reward_models;
  std::vector<SampleRequest> requests;
};

// The frame of a state: a function of its id alone, as a real slot's are of the slot.
LabelFrame FrameOf(uint64_t state_id, const std::string& actor) {
  std::mt19937_64 rng(state_id);
  std::normal_distribution<float> n(0.f, 1.f);
  LabelFrame f;
  f.round = static_cast<uint32_t>(PlaceOf(state_id).round);
  f.state_id = state_id;
  f.actor_id = actor;
  for (int i = 0; i < 11; ++i) f.state.push_back(n(rng));
  f.oracle_reward = f.state[0];
  return f;
}

// `steps` rows of `slot` from its step `first` by `actor` with policy `version`: each row a
// function of (slot, step) alone.
RolloutChunk ChunkOf(uint64_t version, uint32_t slot, uint64_t first, int steps,
                     const std::string& actor = "actor-0") {
  RolloutChunk c;
  c.actor_id = actor;
  c.slot = slot;
  c.first_step = first;
  c.episode_step = static_cast<uint32_t>(first % 50);
  c.policy_version = version;
  c.Reserve(steps, 11, 2);
  double obs[11], next[11], action[2];
  for (int t = 0; t < steps; ++t) {
    const uint64_t step = first + static_cast<uint64_t>(t);
    std::mt19937_64 rng(SeedOf(slot, "row", {step}));
    std::normal_distribution<double> n(0.0, 1.0);
    for (double& x : obs) x = n(rng);
    for (double& x : next) x = n(rng);
    for (double& x : action) x = n(rng);
    c.Append(obs, next, action, -1.0, false, (step + 1) % 50 == 0, next[0]);
  }
  const uint64_t end = first + static_cast<uint64_t>(steps);
  c.end = FreshSlot(slot);
  c.end.steps = end;
  c.end.episode = end / 50;
  c.end.episode_step = static_cast<uint32_t>(end % 50);
  c.end.started = true;
  c.end.physics = {static_cast<double>(end), 0.5, -0.25, static_cast<double>(slot)};
  c.end.rng_position = 3 * end;
  return c;
}

// The whole ranking of a round's states: those of the lower oracle reward below the others.
ClusterRanking RankingOf(const SampleRequest& r) {
  std::vector<std::pair<float, uint64_t>> by_reward;
  for (uint32_t k = 0; k < r.slots; ++k) {
    const int share = SampleShare(static_cast<int>(r.states_wanted), static_cast<int>(r.slots),
                                  static_cast<int>(k));
    for (int j = 0; j < share; ++j) {
      const uint64_t id = StateId(r.round, k, static_cast<uint32_t>(j));
      by_reward.emplace_back(static_cast<float>(FrameOf(id, "").oracle_reward), id);
    }
  }
  std::sort(by_reward.begin(), by_reward.end());
  ClusterRanking ranking;
  ranking.round = r.round;
  ranking.labeler_id = "simulated-0";
  ranking.labeler_kind = "simulated";
  ranking.human_seconds = 45;
  ranking.clusters.resize(2);
  for (size_t i = 0; i < by_reward.size(); ++i) {
    ranking.clusters[i < by_reward.size() / 2 ? 0 : 1].push_back(by_reward[i].second);
  }
  return ranking;
}

class ClrvisLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    options_.env = "reacher";
    options_.seed = 3;
    options_.ppo.n_steps = 64;
    options_.ppo.batch_size = 32;
    options_.ppo.n_epochs = 1;
    options_.ppo.hidden = {8};
    options_.reward_model.hidden = {8};
    options_.reward_model.batch_size = 16;
    options_.reward_model.initial_steps = 5;
    options_.reward_model.steps_per_round = 3;
    options_.learner.feedback_interval = 128;  // two updates a round
    options_.learner.rounds = 2;
    options_.learner.states_per_round = 20;
    options_.run_dir = Dir("run");
  }
  std::string Dir(const std::string& name) {
    const std::string dir = ::testing::TempDir() + "/clrvis_loop_" + std::to_string(getpid()) +
                            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                            "_" + name;
    std::system(("rm -rf " + dir).c_str());
    return dir;
  }
  std::unique_ptr<ClrvisLoop> Make(bool resume = false, RecordingOutputs* out = nullptr) {
    options_.resume = resume;
    // from a copy that is gone when the loop runs: the loop keeps nothing of its options' memory
    auto loop = ClrvisLoop::Create(LoopOptions(options_), &clock_, out ? out : &out_);
    EXPECT_TRUE(loop.ok()) << loop.status().ToString();
    return loop.ok() ? std::move(*loop) : nullptr;
  }
  void Tick(ClrvisLoop* loop) { ASSERT_TRUE(loop->Tick().ok()); }

  // `count` states of sample slot `slot` of `request`, from its j-th on, by the actor it was
  // given to
  void SendFrames(ClrvisLoop* loop, const SampleRequest& request, uint32_t slot, int count,
                  int from = 0) {
    std::string actor = "actor-0";
    for (const SampleWork& w : request.work) {
      if (w.slot == slot) actor = w.actor_id;
    }
    for (int j = from; j < from + count; ++j) {
      loop->OnFrame(FrameOf(StateId(request.round, slot, static_cast<uint32_t>(j)), actor));
    }
  }
  void SendRound(ClrvisLoop* loop, const SampleRequest& request) {
    for (uint32_t k = 0; k < request.slots; ++k) {
      SendFrames(loop, request, k,
                 SampleShare(static_cast<int>(request.states_wanted),
                             static_cast<int>(request.slots), static_cast<int>(k)));
    }
  }
  // every work item of the policy last published, as one chunk each
  void SendRollout(ClrvisLoop* loop) {
    const RecordingOutputs::Policy& p = out_.policies.back();
    for (const SlotWork& w : p.order.work) {
      loop->OnChunk(
          ChunkOf(p.version, w.slot, w.start.steps, static_cast<int>(w.steps), w.actor_id));
    }
  }
  void Hear(ClrvisLoop* loop, std::initializer_list<const char*> actors) {
    for (const char* a : actors) loop->OnActorStatus(a);
  }
  // a round's feedback phase, from the actors' statuses to the fit and the rollout's policy
  void GiveFeedback(ClrvisLoop* loop) {
    Hear(loop, {"actor-0"});
    Tick(loop);
    const SampleRequest request = out_.requests.back();
    SendRound(loop, request);
    loop->OnRanking(RankingOf(request));
    Tick(loop);  // the fit
    Tick(loop);  // the policy with its rollout
  }
  // the training phase: updates on the rollouts of the policies published
  void Train(ClrvisLoop* loop, int updates) {
    for (int u = 0; u < updates; ++u) {
      Hear(loop, {"actor-0"});
      SendRollout(loop);
      Tick(loop);
    }
  }
  std::vector<std::string> Lines(const std::string& name) {
    std::ifstream in(options_.run_dir + "/" + name);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }

  LoopOptions options_;
  ManualClock clock_;
  RecordingOutputs out_;
};

TEST_F(ClrvisLoopTest, WaitsForTheRunsActorsThenAsksForTheRoundsSampleSlots) {
  options_.actors = 2;
  auto loop = Make();
  Tick(loop.get());
  EXPECT_TRUE(out_.requests.empty());  // no actor yet
  EXPECT_TRUE(out_.policies.empty());
  Hear(loop.get(), {"actor-1"});
  Tick(loop.get());
  EXPECT_TRUE(out_.requests.empty());  // one of the run's two
  Hear(loop.get(), {"actor-1", "actor-0"});
  Tick(loop.get());
  // the policy to sample with (no rollout), then the request: the slots dealt in id order
  ASSERT_EQ(out_.policies.size(), 1u);
  EXPECT_TRUE(out_.policies[0].order.work.empty());
  EXPECT_EQ(out_.policies[0].order.seed, 3u);
  ASSERT_EQ(out_.requests.size(), 1u);
  const SampleRequest& r = out_.requests[0];
  EXPECT_EQ(r.round, 0u);
  EXPECT_EQ(r.states_wanted, 20u);
  EXPECT_EQ(r.slots, 2u);
  EXPECT_EQ(r.policy_version, out_.policies[0].version);
  EXPECT_EQ(r.work, (std::vector<SampleWork>{{0, "actor-0"}, {1, "actor-1"}}));
  EXPECT_EQ(r.seed, SeedOf(3, "round", {0}));
  EXPECT_EQ(r.states_per_episode, 10u);
  EXPECT_TRUE(r.mixed_policy);
  Tick(loop.get());
  EXPECT_EQ(out_.requests.size(), 1u);  // asked once
  EXPECT_EQ(loop->phase(), LoopPhase::kFeedback);
  // versions and request numbers carry the session (the first) in their top half
  EXPECT_EQ(out_.policies[0].version >> 32, 1u);
  EXPECT_EQ(r.request >> 32, 1u);
}

TEST_F(ClrvisLoopTest, ASessionsFirstRoundStopsWithAnErrorNamingTheMissingActors) {
  options_.actors = 3;
  options_.learner.actors_wait_s = 30;
  auto loop = Make();
  Hear(loop.get(), {"actor-0"});
  Tick(loop.get());
  clock_.Advance(29);
  Hear(loop.get(), {"actor-0"});
  EXPECT_TRUE(loop->Tick().ok());
  clock_.Advance(2);
  Hear(loop.get(), {"actor-0"});
  const Status s = loop->Tick();
  EXPECT_EQ(s.code(), StatusCode::kDeadlineExceeded);
  EXPECT_NE(s.message().find("2 are missing; live: actor-0"), std::string::npos) << s.message();
  EXPECT_TRUE(out_.requests.empty());
}

TEST_F(ClrvisLoopTest, FitsOnceAllTheRoundsStatesAndItsFeedbackAreThere) {
  auto loop = Make();
  Hear(loop.get(), {"actor-0"});
  Tick(loop.get());
  const SampleRequest request = out_.requests.back();
  SendFrames(loop.get(), request, 0, 12);
  loop->OnRanking(RankingOf(request));
  Tick(loop.get());
  EXPECT_TRUE(out_.reward_models.empty());  // waits for the round's other states
  EXPECT_EQ(loop->phase(), LoopPhase::kFeedback);
  LabelFrame stranger = FrameOf(StateId(0, 0, 20), "actor-0");  // past the slot's share
  loop->OnFrame(stranger);
  EXPECT_EQ(loop->counters().malformed_frames, 1u);
  SendFrames(loop.get(), request, 0, 13, 7);  // states 7..19 (7..11 again)
  Tick(loop.get());
  ASSERT_EQ(out_.reward_models.size(), 1u);
  EXPECT_EQ(out_.reward_models[0].version, 1u);
  EXPECT_EQ(out_.reward_models[0].round, 0u);
  EXPECT_EQ(loop->phase(), LoopPhase::kTraining);
  EXPECT_EQ(loop->dataset().rankings().size(), 1u);
  EXPECT_EQ(loop->dataset().num_states(), 20u);
  EXPECT_EQ(loop->counters().reward_fits, 1u);
}

TEST_F(ClrvisLoopTest, DealsTheRolloutsSlotsToTheLiveActors) {
  options_.actors = 2;
  options_.envs = 2;  // four rollout slots of 16 steps
  auto loop = Make();
  Hear(loop.get(), {"actor-0", "actor-1"});
  Tick(loop.get());
  SendRound(loop.get(), out_.requests.back());
  loop->OnRanking(RankingOf(out_.requests.back()));
  Tick(loop.get());
  Hear(loop.get(), {"actor-0", "actor-1"});
  Tick(loop.get());
  const RolloutOrder& order = out_.policies.back().order;
  ASSERT_EQ(order.work.size(), 4u);
  for (uint32_t k = 0; k < 4; ++k) {
    EXPECT_EQ(order.work[k].slot, k);
    EXPECT_EQ(order.work[k].actor_id, k % 2 == 0 ? "actor-0" : "actor-1");
    EXPECT_EQ(order.work[k].steps, 16u);
    EXPECT_EQ(order.work[k].start, FreshSlot(k));
  }
}

TEST_F(ClrvisLoopTest, TrainsOnChunksOfThePublishedParametersPlacedBySlot) {
  auto loop = Make();
  GiveFeedback(loop.get());
  const uint64_t v = out_.policies.back().version;
  loop->OnChunk(ChunkOf(v + 5, 0, 0, 64));  // weights never published
  EXPECT_EQ(loop->counters().malformed_chunks, 1u);
  RolloutChunk bad = ChunkOf(v, 0, 0, 64);
  bad.obs_dim = 17;
  loop->OnChunk(bad);
  loop->OnChunk(ChunkOf(v, 1, 0, 64));   // a slot the run does not have
  loop->OnChunk(ChunkOf(v, 0, 30, 10));  // steps 0..29 never came: a gap
  EXPECT_EQ(loop->counters().malformed_chunks, 4u);
  loop->OnChunk(ChunkOf(v, 0, 0, 40));
  Tick(loop.get());
  EXPECT_EQ(loop->ppo().update(), 0);    // 40 of 64 steps
  loop->OnChunk(ChunkOf(v, 0, 0, 20));   // had already: nothing taken
  loop->OnChunk(ChunkOf(v, 0, 30, 34));  // 24 of it new
  Tick(loop.get());
  EXPECT_EQ(loop->ppo().update(), 1);
  EXPECT_EQ(loop->counters().chunks, 3u);
  EXPECT_EQ(loop->ppo().slot_state(0).steps, 64u);
  // new parameters, a new version, from where the slot got: chunks of the old one are stale
  const RecordingOutputs::Policy& next = out_.policies.back();
  EXPECT_GT(next.version, v);
  ASSERT_EQ(next.order.work.size(), 1u);
  EXPECT_EQ(next.order.work[0].steps, 64u);
  EXPECT_EQ(next.order.work[0].start.steps, 64u);
  loop->OnChunk(ChunkOf(v, 0, 64, 64));
  EXPECT_EQ(loop->counters().stale_chunks, 1u);
  const auto curve = Lines("curve.csv");
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_EQ(curve[0].rfind("update,env_steps,round,episodes,oracle_return", 0), 0u);
  EXPECT_EQ(curve[1].rfind("1,64,0,", 0), 0u) << curve[1];
  EXPECT_EQ(Lines("curve_wall.csv").size(), 2u);
}

TEST_F(ClrvisLoopTest, EndsTheRoundAfterItsStepsThenFinishesTheRun) {
  auto loop = Make();
  GiveFeedback(loop.get());
  Train(loop.get(), 2);  // feedback_interval 128 = two updates
  EXPECT_EQ(loop->round(), 1);
  EXPECT_EQ(loop->phase(), LoopPhase::kFeedback);
  auto metrics = Lines("metrics.csv");
  ASSERT_EQ(metrics.size(), 2u);
  EXPECT_EQ(metrics[1].rfind("0,45.000,128,", 0), 0u) << metrics[1];
  GiveFeedback(loop.get());
  EXPECT_EQ(out_.requests.back().round, 1u);
  EXPECT_EQ(out_.requests.back().seed, SeedOf(3, "round", {1}));
  EXPECT_EQ(out_.reward_models.back().version, 2u);
  EXPECT_EQ(loop->dataset().num_states(), 40u);  // round 1's ids are its own
  Train(loop.get(), 2);
  EXPECT_TRUE(loop->done());
  EXPECT_TRUE(out_.policies.back().order.work.empty());  // the final policy: actors hold still
  metrics = Lines("metrics.csv");
  ASSERT_EQ(metrics.size(), 3u);
  EXPECT_EQ(metrics[2].rfind("1,90.000,256,", 0), 0u) << metrics[2];
  EXPECT_EQ(Lines("metrics_wall.csv").size(), 3u);
  EXPECT_EQ(Lines("curve.csv").size(), 5u);
  const NodeReport report = loop->Report();
  EXPECT_EQ(report.health, Health::kStopping);
  EXPECT_EQ(report.Counter("finished"), std::optional<uint64_t>(1));
  EXPECT_EQ(report.Counter("rankings"), std::optional<uint64_t>(2));
  EXPECT_EQ(report.Counter("env_steps"), std::optional<uint64_t>(256));
  // done: nothing more happens
  const size_t published = out_.policies.size();
  clock_.Advance(100);
  Tick(loop.get());
  EXPECT_EQ(out_.policies.size(), published);
}

// An asked actor that goes quiet before its sample slots are complete has them given to the
// live ones by another request of the round, once.
TEST_F(ClrvisLoopTest, GivesALostActorsSampleSlotsToTheLiveOnes) {
  options_.actors = 2;
  auto loop = Make();
  Hear(loop.get(), {"actor-0", "actor-1"});
  Tick(loop.get());
  const SampleRequest first = out_.requests.back();
  SendFrames(loop.get(), first, 0, 10);  // actor-0's whole slot
  SendFrames(loop.get(), first, 1, 4);   // actor-1 sends 4 of its 10, then dies
  for (int s = 0; s < 4; ++s) {          // only actor-0 is heard from now on
    clock_.Advance(1.0);
    Hear(loop.get(), {"actor-0"});
    Tick(loop.get());
  }
  ASSERT_EQ(out_.requests.size(), 2u);
  const SampleRequest& again = out_.requests.back();
  EXPECT_EQ(again.round, 0u);
  EXPECT_GT(again.request, first.request);
  EXPECT_EQ(again.work, (std::vector<SampleWork>{{1, "actor-0"}}));
  EXPECT_EQ(again.seed, first.seed);  // the same slots, the same states
  EXPECT_EQ(again.states_wanted, first.states_wanted);
  EXPECT_EQ(loop->counters().lost_actors, 1u);
  EXPECT_EQ(loop->counters().reasked_states, 6u);
  for (int s = 0; s < 3; ++s) {
    clock_.Advance(1.0);
    Hear(loop.get(), {"actor-0"});
    Tick(loop.get());
  }
  EXPECT_EQ(out_.requests.size(), 2u);   // handed on once
  SendFrames(loop.get(), again, 1, 10);  // the whole slot again: 4 of them repeated
  loop->OnRanking(RankingOf(first));
  Tick(loop.get());
  EXPECT_EQ(loop->phase(), LoopPhase::kTraining);
  EXPECT_EQ(loop->dataset().num_states(), 20u);
}

TEST_F(ClrvisLoopTest, AStalledRolloutIsAskedAgainFromWhereItsSlotGot) {
  auto loop = Make();
  GiveFeedback(loop.get());
  const RecordingOutputs::Policy before = out_.policies.back();
  loop->OnChunk(ChunkOf(before.version, 0, 0, 20));
  clock_.Advance(options_.learner.rollout_timeout_s + 0.5);
  Hear(loop.get(), {"actor-0"});
  Tick(loop.get());
  EXPECT_EQ(loop->counters().republished, 1u);
  const RecordingOutputs::Policy& after = out_.policies.back();
  EXPECT_EQ(after.version, before.version + 1);
  ASSERT_EQ(after.order.work.size(), 1u);
  EXPECT_EQ(after.order.work[0].steps, 44u);  // what is missing, from the state it reached
  EXPECT_EQ(after.order.work[0].start, ChunkOf(before.version, 0, 0, 20).end);
  // the same parameters: chunks of the version before still count
  loop->OnChunk(ChunkOf(before.version, 0, 20, 44));
  EXPECT_EQ(loop->counters().stale_chunks, 0u);
  Tick(loop.get());
  EXPECT_EQ(loop->ppo().update(), 1);
}

TEST_F(ClrvisLoopTest, StaleAndMalformedInputsAreCountedAndDropped) {
  auto loop = Make();
  Hear(loop.get(), {"actor-0"});
  Tick(loop.get());
  const SampleRequest request = out_.requests.back();
  LabelFrame f;
  f.round = 5;  // another round
  f.state.assign(11, 0.f);
  loop->OnFrame(f);
  f.round = 0;
  f.state.assign(3, 0.f);
  loop->OnFrame(f);
  f.state.assign(11, NAN);
  loop->OnFrame(f);
  EXPECT_EQ(loop->counters().stale_frames, 1u);
  EXPECT_EQ(loop->counters().malformed_frames, 2u);
  SendRound(loop.get(), request);
  ClusterRanking one_cluster = RankingOf(request);
  const ClusterRanking good = one_cluster;
  one_cluster.clusters.pop_back();
  loop->OnRanking(one_cluster);
  ClusterRanking later = good;
  later.round = 3;
  loop->OnRanking(later);
  ComparisonSet empty;
  loop->OnComparisons(empty);
  EXPECT_EQ(loop->counters().malformed_feedback, 2u);
  EXPECT_EQ(loop->counters().stale_feedback, 1u);
  ClusterRanking strangers = good;  // states that are not the round's
  strangers.clusters[0].push_back(StateId(0, 5, 0));
  loop->OnRanking(strangers);
  Tick(loop.get());
  EXPECT_TRUE(out_.reward_models.empty());  // nothing was applied
  EXPECT_EQ(loop->counters().malformed_feedback, 3u);
  loop->OnRanking(good);
  Tick(loop.get());
  EXPECT_EQ(out_.reward_models.size(), 1u);
  loop->OnRanking(good);  // training now: the round's feedback is in
  EXPECT_EQ(loop->counters().stale_feedback, 2u);
}

// Stopped mid-round and created again on the same folder, the loop goes on where its
// checkpoint left it with every acknowledged ranking, and publishes what the others need.
TEST_F(ClrvisLoopTest, AResumedLoopGoesOnFromItsCheckpoint) {
  auto loop = Make();
  GiveFeedback(loop.get());
  Train(loop.get(), 1);
  const nn::VecX<float> params = loop->ppo().params();
  const uint64_t last_version = out_.policies.back().version;
  ASSERT_TRUE(loop->Stop().ok());
  loop.reset();
  EXPECT_FALSE(ClrvisLoop::Create(options_, &clock_, &out_).ok());  // a run is there: --resume
  out_ = RecordingOutputs();
  auto resumed = Make(/*resume=*/true);
  EXPECT_TRUE(resumed->resumed());
  EXPECT_EQ(resumed->resumed_round(), 0);
  EXPECT_EQ(resumed->phase(), LoopPhase::kTraining);
  EXPECT_EQ(resumed->ppo().update(), 1);
  EXPECT_TRUE(resumed->ppo().params() == params);
  EXPECT_EQ(resumed->dataset().rankings().size(), 1u);
  Hear(resumed.get(), {"actor-0"});
  ASSERT_TRUE(resumed->Start().ok());
  ASSERT_EQ(out_.reward_models.size(), 1u);  // the embedder's reward model again
  EXPECT_EQ(out_.reward_models[0].version, 1u);
  ASSERT_EQ(out_.policies.size(), 1u);  // and the rollout, under a version of the new session
  ASSERT_EQ(out_.policies[0].order.work.size(), 1u);
  EXPECT_EQ(out_.policies[0].order.work[0].start.steps, 64u);
  EXPECT_GT(out_.policies[0].version, last_version);
  EXPECT_EQ(out_.policies[0].version >> 32, 2u);
  Train(resumed.get(), 1);
  EXPECT_EQ(resumed->round(), 1);
  EXPECT_EQ(Lines("curve.csv").size(), 3u);  // no row twice
  EXPECT_EQ(Lines("metrics.csv").size(), 2u);
}

// A person's ranking the labeler logged but the learner never acknowledged is taken from the
// human labeler's log when the run resumes, once the round's states are there again.
TEST_F(ClrvisLoopTest, AResumedRunTakesThePersonsLoggedRanking) {
  const std::vector<uint64_t> ids = {StateId(0, 0, 0), StateId(0, 0, 1), StateId(0, 0, 2)};
  std::system(("mkdir -p " + options_.run_dir).c_str());
  options_.human_log = options_.run_dir + "/human_rankings.jsonl";
  std::ofstream(options_.human_log)
      << R"({"round":0,"env":"reacher","labeler_id":"human-0","human_seconds":61,"clusters":[)"
      << "[" << ids[0] << "," << ids[1] << "],[" << ids[2] << "]]}\n";
  auto resumed = Make(/*resume=*/true);
  Hear(resumed.get(), {"actor-0"});
  Tick(resumed.get());
  ASSERT_EQ(out_.requests.size(), 1u);
  SendRound(resumed.get(), out_.requests.back());
  Tick(resumed.get());
  EXPECT_EQ(resumed->phase(), LoopPhase::kTraining);
  ASSERT_EQ(resumed->dataset().rankings().size(), 1u);
  EXPECT_EQ(resumed->dataset().rankings()[0].labeler_kind, "human");
  EXPECT_EQ(resumed->dataset().human_seconds(), 61);
}

TEST_F(ClrvisLoopTest, OptionsAreValidated) {
  options_.learner.rounds = 0;
  EXPECT_FALSE(ClrvisLoop::Create(options_, &clock_, &out_).ok());
  options_.learner.rounds = 2;
  options_.env = "hopper";
  EXPECT_FALSE(ClrvisLoop::Create(options_, &clock_, &out_).ok());
  options_.env = "reacher";
  options_.actors = 0;
  EXPECT_FALSE(ClrvisLoop::Create(options_, &clock_, &out_).ok());
  options_.actors = 1;
  options_.run_dir.clear();
  EXPECT_FALSE(ClrvisLoop::Create(options_, &clock_, &out_).ok());
}

// --- repeatability --------------------------------------------------------------------------

// A world around a loop: actors that answer what the loop publishes with frames and rows that
// are functions of state ids and slots alone (as the real actors' are: core/rollout_slot.h),
// in chunks of `chunk_rows`, and a labeler that ranks every round it is asked for. What they
// send arrives `per_tick` messages a tick (what was sent to a learner that died arrives at the
// next one, as DDS samples in flight would). An actor in `dead` is not heard and sends nothing
// more.
struct World {
  std::vector<std::string> actors = {"actor-0", "actor-1"};
  std::set<std::string> dead;
  int chunk_rows = 24;
  size_t per_tick = 3;
  bool reverse = false;  // answer the work in the opposite order
  size_t requests_seen = 0, policies_seen = 0;
  struct Message {
    std::string actor;  // empty: the labeler's
    std::function<void(ClrvisLoop*)> deliver;
  };
  std::deque<Message> in_flight;

  void Answer(const RecordingOutputs& out) {
    for (; requests_seen < out.requests.size(); ++requests_seen) {
      const SampleRequest r = out.requests[requests_seen];
      std::vector<SampleWork> work = r.work;
      if (reverse) std::reverse(work.begin(), work.end());
      for (const SampleWork& w : work) {
        const int share = SampleShare(static_cast<int>(r.states_wanted), static_cast<int>(r.slots),
                                      static_cast<int>(w.slot));
        for (int j = 0; j < share; ++j) {
          const LabelFrame f =
              FrameOf(StateId(r.round, w.slot, static_cast<uint32_t>(j)), w.actor_id);
          in_flight.push_back({w.actor_id, [f](ClrvisLoop* loop) { loop->OnFrame(f); }});
        }
      }
      const ClusterRanking ranking = RankingOf(r);
      in_flight.push_back({"", [ranking](ClrvisLoop* loop) { loop->OnRanking(ranking); }});
    }
    for (; policies_seen < out.policies.size(); ++policies_seen) {
      const RecordingOutputs::Policy& p = out.policies[policies_seen];
      std::vector<SlotWork> work = p.order.work;
      if (reverse) std::reverse(work.begin(), work.end());
      for (const SlotWork& w : work) {
        for (uint32_t done = 0; done < w.steps; done += static_cast<uint32_t>(chunk_rows)) {
          const int rows = static_cast<int>(std::min<uint32_t>(chunk_rows, w.steps - done));
          const RolloutChunk c = ChunkOf(p.version, w.slot, w.start.steps + done, rows, w.actor_id);
          in_flight.push_back({w.actor_id, [c](ClrvisLoop* loop) { loop->OnChunk(c); }});
        }
      }
    }
  }
  void Deliver(ClrvisLoop* loop) {
    for (size_t n = 0; n < per_tick && !in_flight.empty(); in_flight.pop_front()) {
      const Message& m = in_flight.front();
      if (!m.actor.empty() && dead.count(m.actor) != 0) continue;  // it died before sending
      m.deliver(loop);
      ++n;
    }
  }
  void Hear(ClrvisLoop* loop) const {
    for (const std::string& a : actors) {
      if (dead.count(a) == 0) loop->OnActorStatus(a);
    }
  }
};

// The files of a run that hold what it computed.
std::string RunBytes(const std::string& dir) {
  std::string all;
  for (const char* f : {"curve.csv", "metrics.csv", "comparisons.log", "learner.ckpt"}) {
    std::ifstream in(dir + "/" + f, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    all += std::string(f) + ":" + s.str() + "\n";
  }
  return all;
}

class RepeatableLoopTest : public ClrvisLoopTest {
 protected:
  void SetUp() override {
    ClrvisLoopTest::SetUp();
    options_.actors = 2;
    options_.envs = 2;  // four rollout and sample slots
    options_.learner.rollout_timeout_s = 2;
  }
  // A whole run in `dir` with `world`; `kill_at` > 0: the learner is dropped without a word at
  // that tick (as by SIGKILL: only what it made durable stays) and resumed. `lose` > 0: actor-1
  // dies at that tick. Returns the run's files.
  std::string Run(const std::string& name, World world, int kill_at = 0, int lose = 0) {
    options_.run_dir = Dir(name);
    auto out = std::make_unique<RecordingOutputs>();
    auto loop = Make(false, out.get());
    EXPECT_TRUE(loop->Start().ok());
    for (int tick = 1; tick < 2000 && !loop->done(); ++tick) {
      if (tick == lose) world.dead.insert("actor-1");
      if (tick == kill_at) {
        loop.reset();  // no Stop(): nothing more reaches the disk
        out = std::make_unique<RecordingOutputs>();
        world.requests_seen = world.policies_seen = 0;
        loop = Make(true, out.get());
        world.Hear(loop.get());
        EXPECT_TRUE(loop->Start().ok());
      }
      clock_.Advance(0.25);
      world.Hear(loop.get());
      world.Answer(*out);
      world.Deliver(loop.get());
      const Status s = loop->Tick();
      EXPECT_TRUE(s.ok()) << s.ToString();
      if (!s.ok()) break;
      ticks_ = tick;
    }
    EXPECT_TRUE(loop->done()) << name;
    return RunBytes(options_.run_dir);
  }
  int ticks_ = 0;  // of the last run
};

TEST_F(RepeatableLoopTest, TheSameRunGivesTheSameBytes) {
  const std::string a = Run("a", World());
  EXPECT_EQ(Run("b", World()), a);
  EXPECT_NE(a.find("metrics.csv:round,"), std::string::npos);
}

TEST_F(RepeatableLoopTest, HoweverTheWorkIsDealtAndAnswered) {
  const std::string a = Run("a", World());
  World four;  // more actors than the layout's, answering in the other order, in other chunks
  four.actors = {"actor-0", "actor-1", "actor-2", "actor-3"};
  four.reverse = true;
  four.chunk_rows = 5;
  EXPECT_EQ(Run("four", four), a);
}

TEST_F(RepeatableLoopTest, WhicheverActorDies) {
  const std::string a = Run("a", World());
  ASSERT_GT(ticks_, 20);
  for (int lose : {2, ticks_ / 4, ticks_ / 2, ticks_ - 2}) {
    EXPECT_EQ(Run("lose" + std::to_string(lose), World(), 0, lose), a) << "lost at tick " << lose;
  }
}

TEST_F(RepeatableLoopTest, WhereverTheLearnerIsKilledAndResumed) {
  const std::string a = Run("a", World());
  const int ticks = ticks_;
  ASSERT_GT(ticks, 20);
  for (int kill = 1; kill <= ticks; ++kill) {  // at every tick of the run
    EXPECT_EQ(Run("kill" + std::to_string(kill), World(), kill), a) << "killed at tick " << kill;
  }
}

}  // namespace
}  // namespace clrvis
