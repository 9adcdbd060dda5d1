// The CLRVis loop's test fixture (learner/clrvis_loop_test.cc, clrvis_loop_recovery_test.cc,
// clrvis_loop_repeat_test.cc): outputs that record what the loop published, frames, chunks and
// rankings that are functions of their ids alone, and a fixture with a manual clock and a small
// run's options that feeds a loop its actors' statuses, a round's states and feedback, and
// rollouts.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <deque>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/random.h"
#include "learner/clrvis_loop.h"

namespace clrvis {
namespace {

// What the loop published, in order.
class RecordingOutputs : public LoopOutputs {
 public:
  struct Policy {
    uint64_t version;
    RolloutOrder order;
    std::vector<float> params;
  };
  Status PublishPolicy(const PolicySnapshot& policy, const RolloutOrder& order) override {
    policies.push_back({policy.version, order, policy.params});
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
    dirs_.push_back(dir);
    return dir;
  }
  // a passed test leaves nothing in the temporary folder (a failed one its files, to look at)
  void TearDown() override {
    if (HasFailure()) return;
    for (const std::string& dir : dirs_) std::system(("rm -rf " + dir).c_str());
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
  // the first round asked of actor-0, its states all in, the loop waiting for its feedback;
  // the request it was
  SampleRequest AwaitFeedback(ClrvisLoop* loop) {
    Hear(loop, {"actor-0"});
    Tick(loop);
    const SampleRequest request = out_.requests.back();
    SendRound(loop, request);
    Tick(loop);
    return request;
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
  std::vector<std::string> dirs_;  // made by Dir()
  ManualClock clock_;
  RecordingOutputs out_;
};

}  // namespace
}  // namespace clrvis
