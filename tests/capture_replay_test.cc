// Nodes tested from the committed captures (tests/data/captures, made by
// tests/data/make_captures.sh from a real run of tests/data/captures/reacher.yaml): each test
// starts one real node process with that run's config and feeds it the recorded traffic with
// `clrvis replay`, nothing else of the system running.
//  - an embedder fed the rounds' requests, frames and reward models builds the maps the live
//    embedder built, bit for bit (round 1's joins the reward model's embedding), on the
//    recording's threads (one per core) or on 1 or 3;
//  - no leakage: a learner fed the rollout chunks with every oracle reward scrambled (and the
//    frames' too) trains exactly the policy it trains on the chunks as recorded.
// (A learner fed the whole recorded run: capture_run_replay_test.cc.)
#include "tests/capture_replay_fixture.h"

namespace clrvis {
namespace {

// An embedder fed round 0's request and frames, then round 1's request, frames and the reward
// model fitted after round 0, publishes exactly the two maps the live embedder published, with
// any number of threads.
TEST_F(CaptureReplayTest, AnEmbedderFedTheFramesBuildsTheLiveMaps) {
  SKIP_UNLESS_THE_RECORDING_BUILD();
  const Capture round = Load("round.mcap");
  const auto live = round.Samples<msg::StateMap>();
  ASSERT_EQ(live.size(), 2u);
  ASSERT_EQ(live[1].second.reward_model_version(), 1u);  // round 1 joined the reward model
  auto maps = std::move(dds::Reader<msg::StateMap>::Create(participant_.get())).value();
  const std::string topics = "clrvis/SampleRequest,clrvis/LabelFrame,clrvis/RewardModelWeights";
  for (const int threads : {0, 1, 3}) {
    SCOPED_TRACE("embedder.threads " + std::to_string(threads));
    ChildProcess embedder = StartNode(
        "embedder", {},
        threads == 0 ? kConfig : ConfigWith("embedder", "threads: " + std::to_string(threads)));
    // each round up to the moment its live map came out (the reward model fitted on a round's
    // ranking came after its map)
    double from = 0;
    for (size_t k = 0; k < live.size(); ++k) {
      Replay(kCaptures + "round.mcap",
             {"--topics", topics, "--start", Seconds(from), "--end", Seconds(live[k].first)});
      msg::StateMap m;
      ASSERT_TRUE(maps->TakeWithin(120s, &m).ok()) << "round " << k;
      EXPECT_EQ(m.round(), live[k].second.round());
      EXPECT_EQ(m.reward_model_version(), live[k].second.reward_model_version());
      EXPECT_EQ(m.state_ids(), live[k].second.state_ids());
      EXPECT_EQ(m.xy(), live[k].second.xy()) << "round " << k;  // float for float
      from = live[k].first + 1e-9;
    }
    embedder.Signal(SIGINT);
    EXPECT_EQ(embedder.Wait(30s), std::optional<int>(0));
  }
}

// Replaying round 0's actor statuses, frames and ranking, then the chunks of round 0's first
// rollout:
// with every oracle reward in the chunks and frames scrambled, the learner's next policy is
// bit for bit the one it trains on the chunks as recorded; the scrambled rewards did reach it
// (its episode log differs).
TEST_F(CaptureReplayTest, ScrambledOracleRewardsLeaveTheTrainedPolicyBitIdentical) {
  const Capture round = Load("round.mcap");
  const Capture rollout = Load("rollout.mcap");
  const auto live_weights = rollout.Samples<msg::PolicyWeights>();
  // the first rollout's parameters: the first weights that asked for a rollout
  const auto first_rollout =
      std::find_if(live_weights.begin(), live_weights.end(),
                   [](const auto& w) { return !w.second.rollout().empty(); });
  ASSERT_NE(first_rollout, live_weights.end());
  const uint64_t version = first_rollout->second.version();
  struct Trained {
    msg::PolicyWeights next;
    std::string curve;
  };
  std::vector<Trained> trained;
  for (bool scramble : {false, true}) {
    std::mt19937_64 rng(7);
    std::normal_distribution<float> noise(0.f, 100.f);
    // the learner's inputs up to its first rollout: the frames and ranking of round 0 ...
    std::vector<Recorded> feedback;
    for (const Recorded& r : round.messages) {
      if (r.topic == "clrvis/ClusterRanking") feedback.push_back(r);
      if (r.topic != "clrvis/LabelFrame") continue;
      Recorded f = r;
      if (scramble) {
        auto frame = Decode<msg::LabelFrame>(r.message.data);
        frame.oracle_reward(noise(rng));
        f.message.data = Encode(frame);
      }
      feedback.push_back(f);
    }
    // ... and the chunks of that rollout
    std::vector<Recorded> chunks;
    for (const Recorded& r : rollout.messages) {
      if (r.topic != "clrvis/RolloutChunk") continue;
      auto chunk = Decode<msg::RolloutChunk>(r.message.data);
      if (chunk.policy_version() != version) continue;
      if (scramble) {
        for (float& x : chunk.oracle_rewards()) x = noise(rng);
      }
      chunks.push_back({r.topic, r.message});
      chunks.back().message.data = Encode(chunk);
    }
    ASSERT_FALSE(chunks.empty());
    const std::string tag = scramble ? "scrambled" : "recorded";
    Write(base_ + "/feedback-" + tag + ".mcap", round, feedback);
    Write(base_ + "/chunks-" + tag + ".mcap", rollout, chunks);

    auto weights = std::move(dds::Reader<msg::PolicyWeights>::Create(participant_.get())).value();
    auto requests = std::move(dds::Reader<msg::SampleRequest>::Create(participant_.get())).value();
    const std::string run_dir = base_ + "/run-" + tag;
    ChildProcess learner = StartNode("learner", {"--run-dir", run_dir});
    ASSERT_TRUE(HearTheActors(rollout, tag)) << tag << ": the learner did not hear both actors";
    msg::SampleRequest request;
    ASSERT_TRUE(requests->TakeWithin(30s, &request).ok()) << tag << ": no request of round 0";
    EXPECT_EQ(request.round(), 0u);
    Replay(base_ + "/feedback-" + tag + ".mcap",
           {"--topics", "clrvis/LabelFrame,clrvis/ClusterRanking"});
    auto take_version = [&](uint64_t v, msg::PolicyWeights* out) {
      return TakeThe<msg::PolicyWeights>(
          weights.get(), [&](const auto& p) { return p.version() == v; }, out);
    };
    msg::PolicyWeights w;
    ASSERT_TRUE(take_version(version, &w)) << tag;
    // the same parameters and split the live learner published for that rollout (a build of
    // the recording's flavour computes them)
    if (recording_build_) {
      EXPECT_EQ(w, first_rollout->second) << tag;
    }
    Replay(base_ + "/chunks-" + tag + ".mcap", {"--topics", "clrvis/RolloutChunk"});
    ASSERT_TRUE(take_version(version + 1, &w)) << tag << ": no update on the replayed chunks";
    learner.Signal(SIGINT);
    EXPECT_EQ(learner.Wait(30s), std::optional<int>(0));
    std::ifstream curve(run_dir + "/curve.csv");
    std::string header, row;
    std::getline(curve, header);
    std::getline(curve, row);
    trained.push_back({w, row});
  }
  EXPECT_EQ(trained[0].next.params(), trained[1].next.params());  // float for float
  EXPECT_EQ(trained[0].next.obs_norm(), trained[1].next.obs_norm());
  // update,env_steps,round,episodes,oracle_return,...: episodes were logged, with other returns
  auto field = [](const std::string& row, int k) {
    std::stringstream s(row);
    std::string f;
    for (int i = 0; i <= k; ++i) std::getline(s, f, ',');
    return f;
  };
  ASSERT_FALSE(trained[0].curve.empty());
  EXPECT_EQ(field(trained[0].curve, 0), "1");
  EXPECT_GT(std::stoi(field(trained[0].curve, 3)), 0);
  EXPECT_NE(field(trained[0].curve, 4), field(trained[1].curve, 4));
}

}  // namespace
}  // namespace clrvis
