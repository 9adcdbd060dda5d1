// The CLRVis loop (Algorithm 1) driven by plain inputs and a manual clock, without DDS: every
// transition of a run (waiting for an actor, asking for a round's states, waiting for the
// feedback and the frames it names, fitting and publishing the reward model, training PPO on
// rollouts of exactly the published parameters, ending a round, finishing), the re-ask of the
// states an actor that went quiet owed, a stalled rollout asked again, stale and malformed
// inputs counted and dropped, and a resumed loop that goes on where the checkpoint left it.
#include "learner/clrvis_loop.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>

namespace clrvis {
namespace {

// What the loop published, in order.
class RecordingOutputs : public LoopOutputs {
 public:
  struct Policy {
    uint64_t version;
    uint32_t rollout_steps;
  };
  Status PublishPolicy(const PolicySnapshot& policy, uint32_t rollout_steps) override {
    policies.push_back({policy.version, rollout_steps});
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
    options_.run_dir = ::testing::TempDir() + "/clrvis_loop_" + std::to_string(getpid()) + "_" +
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + options_.run_dir).c_str());
  }
  std::unique_ptr<ClrvisLoop> Make(bool resume = false) {
    options_.resume = resume;
    // from a copy that is gone when the loop runs: the loop keeps nothing of its options' memory
    auto loop = ClrvisLoop::Create(LoopOptions(options_), &clock_, &out_);
    EXPECT_TRUE(loop.ok()) << loop.status().ToString();
    return loop.ok() ? std::move(*loop) : nullptr;
  }
  void Tick(ClrvisLoop* loop) { ASSERT_TRUE(loop->Tick().ok()); }

  // the frames an actor at `position` of `request` sends: `count` of its share
  void SendFrames(ClrvisLoop* loop, const SampleRequest& request, int position, int count) {
    std::mt19937_64 rng(request.first_state_id + static_cast<uint64_t>(position));
    std::normal_distribution<float> n(0.f, 1.f);
    for (int k = 0; k < count; ++k) {
      LabelFrame f;
      f.round = request.round;
      f.state_id = StateId(request.first_state_id, position, k);
      f.actor_id = request.actor_ids[position];
      for (int i = 0; i < 11; ++i) f.state.push_back(n(rng));
      f.oracle_reward = f.state[0];
      sent_ids_.push_back(f.state_id);
      loop->OnFrame(f);
    }
  }
  // a ranking of every state sent so far: two clusters, the first half below the second
  ClusterRanking RankSent(uint32_t round) {
    ClusterRanking r;
    r.round = round;
    r.labeler_id = "simulated-0";
    r.labeler_kind = "simulated";
    r.human_seconds = 45;
    const size_t half = sent_ids_.size() / 2;
    r.clusters = {{sent_ids_.begin(), sent_ids_.begin() + half},
                  {sent_ids_.begin() + half, sent_ids_.end()}};
    sent_ids_.clear();
    return r;
  }
  // a rollout chunk of `steps` steps of policy `version` from `actor`
  RolloutChunk Chunk(uint64_t version, int steps, const std::string& actor = "actor-0") {
    RolloutChunk c;
    c.actor_id = actor;
    c.policy_version = version;
    c.Reserve(steps, 11, 2);
    std::mt19937_64 rng(version);
    std::normal_distribution<double> n(0.0, 1.0);
    double obs[11], next[11], action[2];
    for (int t = 0; t < steps; ++t) {
      for (double& x : obs) x = n(rng);
      for (double& x : next) x = n(rng);
      for (double& x : action) x = n(rng);
      c.Append(obs, next, action, -1.0, false, (t + 1) % 50 == 0, -0.5);
    }
    return c;
  }
  // a round's feedback phase, from the actors' statuses to the fit
  void GiveFeedback(ClrvisLoop* loop) {
    loop->OnActorStatus("actor-0", 1);
    Tick(loop);
    const SampleRequest request = out_.requests.back();
    SendFrames(loop, request, 0, static_cast<int>(request.states_wanted));
    loop->OnRanking(RankSent(request.round));
    Tick(loop);  // the fit
    Tick(loop);  // the policy with its rollout
  }
  // the training phase: updates of one-rollout chunks of the policy last published
  void Train(ClrvisLoop* loop, int updates) {
    for (int u = 0; u < updates; ++u) {
      loop->OnActorStatus("actor-0", 1);
      loop->OnChunk(Chunk(out_.policies.back().version, 64));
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
  std::vector<uint64_t> sent_ids_;
};

TEST_F(ClrvisLoopTest, WaitsForAnActorThenAsksForTheRoundsStates) {
  auto loop = Make();
  Tick(loop.get());
  EXPECT_TRUE(out_.requests.empty());  // no actor yet
  EXPECT_TRUE(out_.policies.empty());
  loop->OnActorStatus("actor-1", 2);
  loop->OnActorStatus("actor-0", 1);
  Tick(loop.get());
  // the policy to sample with (no rollout), then the request, split between the live actors
  ASSERT_EQ(out_.policies.size(), 1u);
  EXPECT_EQ(out_.policies[0].version, 1u);
  EXPECT_EQ(out_.policies[0].rollout_steps, 0u);
  ASSERT_EQ(out_.requests.size(), 1u);
  const SampleRequest& r = out_.requests[0];
  EXPECT_EQ(r.round, 0u);
  EXPECT_EQ(r.states_wanted, 20u);
  EXPECT_EQ(r.policy_version, 1u);
  EXPECT_EQ(r.actor_ids, (std::vector<std::string>{"actor-0", "actor-1"}));  // in id order
  EXPECT_EQ(r.first_state_id, RoundFirstStateId(0, 0));
  EXPECT_EQ(r.states_per_episode, 10u);
  EXPECT_TRUE(r.mixed_policy);
  Tick(loop.get());
  EXPECT_EQ(out_.requests.size(), 1u);  // asked once
  EXPECT_EQ(loop->phase(), LoopPhase::kFeedback);
}

TEST_F(ClrvisLoopTest, FitsOnceTheFeedbackAndItsFramesAreThere) {
  auto loop = Make();
  loop->OnActorStatus("actor-0", 1);
  Tick(loop.get());
  const SampleRequest request = out_.requests.back();
  SendFrames(loop.get(), request, 0, 12);
  ClusterRanking ranking = RankSent(0);
  ranking.clusters[1].push_back(StateId(request.first_state_id, 0, 12));  // not sent yet
  loop->OnRanking(ranking);
  Tick(loop.get());
  EXPECT_TRUE(out_.reward_models.empty());  // waits for the frame it names
  EXPECT_EQ(loop->phase(), LoopPhase::kFeedback);
  SendFrames(loop.get(), request, 0, 13);  // frames 0..12 (0..11 again)
  Tick(loop.get());
  ASSERT_EQ(out_.reward_models.size(), 1u);
  EXPECT_EQ(out_.reward_models[0].version, 1u);
  EXPECT_EQ(out_.reward_models[0].round, 0u);
  EXPECT_EQ(loop->phase(), LoopPhase::kTraining);
  EXPECT_EQ(loop->dataset().rankings().size(), 1u);
  EXPECT_EQ(loop->dataset().num_states(), 13u);
  EXPECT_EQ(loop->counters().reward_fits, 1u);
  // the rollout is split on the next tick, among the actors heard meanwhile
  EXPECT_EQ(out_.policies.size(), 1u);
  loop->OnActorStatus("actor-1", 1);
  Tick(loop.get());
  ASSERT_EQ(out_.policies.size(), 2u);
  EXPECT_EQ(out_.policies[1].version, 2u);
  EXPECT_EQ(out_.policies[1].rollout_steps, 32u);  // 64 steps over two live envs
}

TEST_F(ClrvisLoopTest, TrainsOnChunksOfThePublishedParametersOnly) {
  auto loop = Make();
  GiveFeedback(loop.get());
  const uint64_t v = out_.policies.back().version;
  loop->OnChunk(Chunk(v + 5, 64));  // weights never published
  EXPECT_EQ(loop->counters().malformed_chunks, 1u);
  RolloutChunk bad = Chunk(v, 64);
  bad.obs_dim = 17;
  loop->OnChunk(bad);
  EXPECT_EQ(loop->counters().malformed_chunks, 2u);
  loop->OnChunk(Chunk(v, 40));
  Tick(loop.get());
  EXPECT_EQ(loop->ppo().update(), 0);  // 40 of 64 steps
  loop->OnChunk(Chunk(v, 40));         // 24 of it taken
  Tick(loop.get());
  EXPECT_EQ(loop->ppo().update(), 1);
  EXPECT_EQ(loop->counters().chunks, 2u);
  // new parameters, a new version: chunks of the old one are stale now
  EXPECT_EQ(out_.policies.back().version, v + 1);
  EXPECT_EQ(out_.policies.back().rollout_steps, 64u);
  loop->OnChunk(Chunk(v, 64));
  EXPECT_EQ(loop->counters().stale_chunks, 1u);
  const auto curve = Lines("curve.csv");
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_EQ(curve[0].rfind("update,env_steps,round,episodes,oracle_return", 0), 0u);
  EXPECT_EQ(curve[1].rfind("1,64,0,", 0), 0u) << curve[1];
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
  // round 1 asks for states numbered above round 0's
  GiveFeedback(loop.get());
  EXPECT_EQ(out_.requests.back().round, 1u);
  EXPECT_EQ(out_.requests.back().first_state_id, RoundFirstStateId(1, 0));
  EXPECT_EQ(out_.reward_models.back().version, 2u);
  Train(loop.get(), 2);
  EXPECT_TRUE(loop->done());
  EXPECT_EQ(out_.policies.back().rollout_steps, 0u);  // the final policy: actors hold still
  metrics = Lines("metrics.csv");
  ASSERT_EQ(metrics.size(), 3u);
  EXPECT_EQ(metrics[2].rfind("1,90.000,256,", 0), 0u) << metrics[2];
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

// An asked actor that goes quiet before sending its share has the rest asked of the live ones
// by another request of the round, 2^32 ids above the last, once.
TEST_F(ClrvisLoopTest, AsksTheLiveActorsForWhatALostActorOwed) {
  auto loop = Make();
  loop->OnActorStatus("actor-0", 1);
  loop->OnActorStatus("actor-1", 1);
  Tick(loop.get());
  const SampleRequest first = out_.requests.back();
  ASSERT_EQ(first.actor_ids.size(), 2u);
  SendFrames(loop.get(), first, 0, 10);  // actor-0's whole share
  SendFrames(loop.get(), first, 1, 4);   // actor-1 sends 4 of its 10, then dies
  for (int s = 0; s < 4; ++s) {          // only actor-0 is heard from now on
    clock_.Advance(1.0);
    loop->OnActorStatus("actor-0", 1);
    Tick(loop.get());
  }
  ASSERT_EQ(out_.requests.size(), 2u);
  const SampleRequest& again = out_.requests.back();
  EXPECT_EQ(again.round, 0u);
  EXPECT_EQ(again.actor_ids, (std::vector<std::string>{"actor-0"}));
  EXPECT_EQ(again.states_wanted, 6u);
  EXPECT_EQ(again.first_state_id, NextRequestFirstStateId(first.first_state_id));
  EXPECT_NE(again.seed, first.seed);
  EXPECT_EQ(loop->counters().lost_actors, 1u);
  EXPECT_EQ(loop->counters().reasked_states, 6u);
  for (int s = 0; s < 3; ++s) {
    clock_.Advance(1.0);
    loop->OnActorStatus("actor-0", 1);
    Tick(loop.get());
  }
  EXPECT_EQ(out_.requests.size(), 2u);  // what it owed is asked once
  SendFrames(loop.get(), again, 0, 6);
  loop->OnRanking(RankSent(0));
  Tick(loop.get());
  EXPECT_EQ(loop->phase(), LoopPhase::kTraining);
  EXPECT_EQ(loop->dataset().num_states(), 20u);
}

TEST_F(ClrvisLoopTest, AStalledRolloutIsAskedAgainUnderANewVersion) {
  auto loop = Make();
  GiveFeedback(loop.get());
  const auto before = out_.policies.back();
  loop->OnChunk(Chunk(before.version, 20));
  clock_.Advance(options_.learner.rollout_timeout_s + 0.5);
  loop->OnActorStatus("actor-0", 2);  // one actor, two envs now
  Tick(loop.get());
  EXPECT_EQ(loop->counters().republished, 1u);
  EXPECT_EQ(out_.policies.back().version, before.version + 1);
  EXPECT_EQ(out_.policies.back().rollout_steps, 22u);  // the 44 missing steps over two envs
  // the same parameters: chunks of the version before still count
  loop->OnChunk(Chunk(before.version, 44));
  EXPECT_EQ(loop->counters().stale_chunks, 0u);
  Tick(loop.get());
  EXPECT_EQ(loop->ppo().update(), 1);
}

TEST_F(ClrvisLoopTest, StaleAndMalformedInputsAreCountedAndDropped) {
  auto loop = Make();
  loop->OnActorStatus("actor-0", 1);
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
  SendFrames(loop.get(), request, 0, 20);
  ClusterRanking one_cluster = RankSent(0);
  ClusterRanking good = one_cluster;
  one_cluster.clusters.pop_back();
  loop->OnRanking(one_cluster);
  ClusterRanking later = good;
  later.round = 3;
  loop->OnRanking(later);
  ComparisonSet empty;
  loop->OnComparisons(empty);
  EXPECT_EQ(loop->counters().malformed_feedback, 2u);
  EXPECT_EQ(loop->counters().stale_feedback, 1u);
  Tick(loop.get());
  EXPECT_TRUE(out_.reward_models.empty());  // nothing was applied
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
  resumed->OnActorStatus("actor-0", 1);
  ASSERT_TRUE(resumed->Start().ok());
  ASSERT_EQ(out_.reward_models.size(), 1u);  // the embedder's reward model again
  EXPECT_EQ(out_.reward_models[0].version, 1u);
  ASSERT_EQ(out_.policies.size(), 1u);  // and the rollout, under a version never used
  EXPECT_EQ(out_.policies[0].rollout_steps, 64u);
  EXPECT_GT(out_.policies[0].version, 3u);
  Train(resumed.get(), 1);
  EXPECT_EQ(resumed->round(), 1);
  EXPECT_EQ(Lines("curve.csv").size(), 3u);  // no row twice
  EXPECT_EQ(Lines("metrics.csv").size(), 2u);
}

// A person's ranking the labeler logged but the learner never acknowledged (it crashed after
// storing the round's states, before the ranking) is taken from the human labeler's log when
// the run resumes.
TEST_F(ClrvisLoopTest, AResumedRunTakesThePersonsLoggedRanking) {
  const std::vector<uint64_t> ids = {RoundFirstStateId(0, 0), RoundFirstStateId(0, 0) + 1,
                                     RoundFirstStateId(0, 0) + 2};
  {
    std::system(("mkdir -p " + options_.run_dir).c_str());
    auto dataset =
        std::move(ComparisonDataset::Open(options_.run_dir + "/comparisons.log", 11)).value();
    ASSERT_TRUE(dataset->AddStates(ids, Eigen::MatrixXd::Random(11, 3)).ok());
  }
  options_.human_log = options_.run_dir + "/human_rankings.jsonl";
  std::ofstream(options_.human_log)
      << R"({"round":0,"env":"reacher","labeler_id":"human-0","human_seconds":61,"clusters":[)"
      << "[" << ids[0] << "," << ids[1] << "],[" << ids[2] << "]]}\n";
  auto resumed = Make(/*resume=*/true);
  resumed->OnActorStatus("actor-0", 1);
  Tick(resumed.get());
  EXPECT_EQ(resumed->phase(), LoopPhase::kTraining);
  ASSERT_EQ(resumed->dataset().rankings().size(), 1u);
  EXPECT_EQ(resumed->dataset().rankings()[0].labeler_kind, "human");
  EXPECT_EQ(resumed->dataset().human_seconds(), 61);
  EXPECT_TRUE(out_.requests.empty());  // the round's states were in: nothing asked
}

TEST_F(ClrvisLoopTest, OptionsAreValidated) {
  options_.learner.rounds = 0;
  EXPECT_FALSE(ClrvisLoop::Create(options_, &clock_, &out_).ok());
  options_.learner.rounds = 2;
  options_.env = "hopper";
  EXPECT_FALSE(ClrvisLoop::Create(options_, &clock_, &out_).ok());
  options_.env = "reacher";
  options_.run_dir.clear();
  EXPECT_FALSE(ClrvisLoop::Create(options_, &clock_, &out_).ok());
}

}  // namespace
}  // namespace clrvis
