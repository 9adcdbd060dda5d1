// The CLRVis loop (Algorithm 1) driven by plain inputs and a manual clock, without DDS: every
// transition of a run (waiting for the run's actors, asking for a round's sample slots, waiting
// for all the round's states and its feedback, fitting and publishing the reward model, dealing
// the rollout's slots to the actors, training PPO on chunks of exactly the published
// parameters placed by slot, ending a round, finishing), stale and malformed inputs counted
// and dropped, and a resumed loop. (Under faults: clrvis_loop_recovery_test.cc; that it
// repeats bit for bit: clrvis_loop_repeat_test.cc.)
#include "learner/clrvis_loop_test_fixture.h"

namespace clrvis {
namespace {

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
  EXPECT_FALSE(r.random_policy);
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
  loop->OnChunk(ChunkOf(v, 1, 0, 64));  // a slot the run does not have: dealt to no one
  EXPECT_EQ(loop->counters().undealt_work, 1u);
  loop->OnChunk(ChunkOf(v, 0, 30, 10));  // steps 0..29 never came: a gap
  EXPECT_EQ(loop->counters().malformed_chunks, 3u);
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

// Under DDS Security an actor id is the certificate's that announced it first; and work of a
// slot is taken only from an actor it was given to.
TEST_F(ClrvisLoopTest, WorkIsTakenOnlyFromTheActorItWasDealtToUnderItsOwnCertificate) {
  auto loop = Make();
  loop->OnActorStatus("actor-0", "actor-host1");
  loop->OnActorStatus("actor-0", "actor-host2");  // another host's key says it is actor-0
  EXPECT_EQ(loop->counters().impersonations, 1u);
  GiveFeedback(loop.get());
  // the round's request names the certificate actor-0's frames are to come under: the
  // embedder's and labeler's frame gates take the learner's word (core/frame_gate.h)
  ASSERT_EQ(out_.requests.back().work.size(), 1u);
  EXPECT_EQ(out_.requests.back().work[0].identity, "actor-host1");
  const uint64_t v = out_.policies.back().version;
  ASSERT_EQ(out_.policies.back().order.work.size(), 1u);
  EXPECT_EQ(out_.policies.back().order.work[0].actor_id, "actor-0");
  loop->OnChunk(ChunkOf(v, 0, 0, 64), "actor-host2");  // the first copy, under another key
  EXPECT_EQ(loop->counters().impersonations, 2u);
  loop->OnActorStatus("actor-9", "actor-host2");
  loop->OnChunk(ChunkOf(v, 0, 0, 64, "actor-9"), "actor-host2");  // its own id, not its slot
  EXPECT_EQ(loop->counters().undealt_work, 1u);
  EXPECT_EQ(loop->counters().chunks, 0u);
  loop->OnChunk(ChunkOf(v, 0, 0, 64), "actor-host1");  // the holder's
  Tick(loop.get());
  EXPECT_EQ(loop->counters().chunks, 1u);
  EXPECT_EQ(loop->ppo().update(), 1);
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
  EXPECT_EQ(out_.requests.back().work.at(0).identity, "");  // no certificates: no binding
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

// learner.first_round_states: random (DRLHP's initial model, the paper's appendix) asks the
// actors for round 0's states from a random policy, and only round 0's
TEST_F(ClrvisLoopTest, ARandomFirstRoundAsksForRandomPolicyStatesOnce) {
  options_.learner.first_round_states = "random";
  auto loop = Make();
  GiveFeedback(loop.get());
  ASSERT_EQ(out_.requests.size(), 1u);
  EXPECT_TRUE(out_.requests[0].random_policy);
  Train(loop.get(), 2);
  GiveFeedback(loop.get());
  EXPECT_EQ(out_.requests.back().round, 1u);
  EXPECT_FALSE(out_.requests.back().random_policy);
  EXPECT_TRUE(out_.requests.back().mixed_policy);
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

}  // namespace
}  // namespace clrvis
