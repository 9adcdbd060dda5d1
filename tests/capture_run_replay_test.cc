// Nodes tested from the committed captures (tests/data/captures, made by
// tests/data/make_captures.sh from a real run of tests/data/captures/reacher.yaml): each test
// starts one real node process with that run's config and feeds it the recorded traffic with
// `clrvis replay`, nothing else of the system running.
// Here a learner is fed the whole recorded run and trains, bit for bit, what the live learner
// trained.
#include "tests/capture_replay_fixture.h"

namespace clrvis {
namespace {

// A learner fed the whole recorded run (the actors' statuses; each round's frames and ranking
// once it asks for the round's states; each rollout's chunks once it publishes the policy that
// asks for them) fits the live learner's reward models and trains its policies, bit for bit,
// and the same on every replay.
TEST_F(CaptureReplayTest, ALearnerFedTheRunFitsTheLiveRewardModelsAndPolicies) {
  SKIP_UNLESS_THE_RECORDING_BUILD();
  const Capture round = Load("round.mcap");
  const Capture rollout = Load("rollout.mcap");
  const auto live_models = round.Samples<msg::RewardModelWeights>();
  const auto live_requests = round.Samples<msg::SampleRequest>();
  const auto live_weights = rollout.Samples<msg::PolicyWeights>();
  ASSERT_EQ(live_models.size(), 2u);
  ASSERT_EQ(live_requests.size(), 2u);
  // the learner's steps in the live order: a round's request (the round's number), or a policy
  // that asked for a rollout (its index in live_weights)
  struct Step {
    double at;
    int round = -1;
    size_t weights = 0;
  };
  std::vector<Step> steps;
  for (const auto& [at, r] : live_requests) steps.push_back({at, static_cast<int>(r.round())});
  const double offset =
      (static_cast<double>(rollout.first_log_time) - static_cast<double>(round.first_log_time)) /
      1e9;
  for (size_t k = 0; k < live_weights.size(); ++k) {
    if (!live_weights[k].second.rollout().empty()) {
      steps.push_back({live_weights[k].first + offset, -1, k});
    }
  }
  std::stable_sort(steps.begin(), steps.end(),
                   [](const Step& a, const Step& b) { return a.at < b.at; });
  struct Replayed {
    std::vector<msg::RewardModelWeights> models;
    std::vector<msg::PolicyWeights> policies;
  };
  std::vector<Replayed> runs;
  for (int run = 0; run < 2; ++run) {
    const std::string tag = "run" + std::to_string(run);
    auto models =
        std::move(dds::Reader<msg::RewardModelWeights>::Create(participant_.get())).value();
    auto weights = std::move(dds::Reader<msg::PolicyWeights>::Create(participant_.get())).value();
    auto requests = std::move(dds::Reader<msg::SampleRequest>::Create(participant_.get())).value();
    ChildProcess learner = StartNode("learner", {"--run-dir", base_ + "/" + tag});
    ASSERT_TRUE(HearTheActors(rollout, tag)) << tag << ": the learner did not hear both actors";
    Replayed out;
    for (const Step& step : steps) {
      if (step.round >= 0) {
        const uint32_t k = static_cast<uint32_t>(step.round);
        msg::SampleRequest request;
        ASSERT_TRUE(TakeThe<msg::SampleRequest>(
            requests.get(), [&](const auto& r) { return r.round() == k; }, &request))
            << tag << ": no request of round " << k;
        EXPECT_EQ(request, live_requests[k].second) << tag << ": round " << k;
        std::vector<Recorded> feedback;
        for (const Recorded& r : round.messages) {
          const bool of_k = (r.topic == "clrvis/LabelFrame" &&
                             Decode<msg::LabelFrame>(r.message.data).round() == k) ||
                            (r.topic == "clrvis/ClusterRanking" &&
                             Decode<msg::ClusterRanking>(r.message.data).round() == k);
          if (of_k) feedback.push_back(r);
        }
        ReplayMessages(tag + "-feedback" + std::to_string(k), round, feedback);
        msg::RewardModelWeights m;
        ASSERT_TRUE(TakeThe<msg::RewardModelWeights>(
            models.get(), [&](const auto& w) { return w.round() == k; }, &m))
            << tag << ": no reward model of round " << k;
        out.models.push_back(m);
      } else {
        const msg::PolicyWeights& live = live_weights[step.weights].second;
        msg::PolicyWeights w;
        ASSERT_TRUE(TakeThe<msg::PolicyWeights>(
            weights.get(), [&](const auto& p) { return p.version() == live.version(); }, &w))
            << tag << ": no policy " << live.version();
        out.policies.push_back(w);
        std::vector<Recorded> chunks;
        for (const Recorded& r : rollout.messages) {
          if (r.topic == "clrvis/RolloutChunk" &&
              Decode<msg::RolloutChunk>(r.message.data).policy_version() == live.version()) {
            chunks.push_back(r);
          }
        }
        ReplayMessages(tag + "-chunks" + std::to_string(live.version()), rollout, chunks);
      }
    }
    // the policy trained on the last rollout
    msg::PolicyWeights last;
    ASSERT_TRUE(TakeThe<msg::PolicyWeights>(
        weights.get(), [&](const auto& p) { return p.rollout().empty(); }, &last))
        << tag << ": no policy after the last rollout";
    out.policies.push_back(last);
    learner.Signal(SIGINT);
    EXPECT_EQ(learner.Wait(30s), std::optional<int>(0));
    runs.push_back(out);
  }
  ASSERT_EQ(runs[0].models.size(), live_models.size());
  for (size_t k = 0; k < live_models.size(); ++k) {
    EXPECT_EQ(runs[0].models[k], live_models[k].second) << "reward model " << k;  // float for float
  }
  for (const msg::PolicyWeights& p : runs[0].policies) {
    const auto live = std::find_if(live_weights.begin(), live_weights.end(), [&](const auto& w) {
      return w.second.version() == p.version();
    });
    ASSERT_NE(live, live_weights.end()) << "policy " << p.version();
    EXPECT_EQ(p.params(), live->second.params()) << "policy " << p.version();
    EXPECT_EQ(p.obs_norm(), live->second.obs_norm()) << "policy " << p.version();
  }
  EXPECT_EQ(runs[0].models, runs[1].models);
  EXPECT_EQ(runs[0].policies, runs[1].policies);
}

}  // namespace
}  // namespace clrvis
