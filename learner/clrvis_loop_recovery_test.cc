// The CLRVis loop under faults, driven by plain inputs and a manual clock, without DDS: a lost
// actor's sample slots handed on, a stalled rollout asked again from where its slots got, a
// round whose feedback is late or whose frame reader made a new participant asked again whole,
// what it publishes again for a participant of its own made anew, a rollout due while no actor
// was live dealt to the next one heard, and a status that always says what the loop waits for.
// (That the results stay the same bytes: clrvis_loop_repeat_test.cc.)
#include "learner/clrvis_loop_test_fixture.h"

namespace clrvis {
namespace {

class ClrvisLoopRecoveryTest : public ClrvisLoopTest {};

// An asked actor that goes quiet before its sample slots are complete has them given to the
// live ones by another request of the round, once.
TEST_F(ClrvisLoopRecoveryTest, GivesALostActorsSampleSlotsToTheLiveOnes) {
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

// The learner's waits are never silent: its status says what the round waits for and since
// when (its actors, its states, its feedback).
TEST_F(ClrvisLoopRecoveryTest, ItsStatusSaysWhatTheRoundWaitsFor) {
  options_.actors = 2;
  auto loop = Make();
  Tick(loop.get());
  EXPECT_EQ(loop->Report().detail.rfind("round 0: waiting for the run's 2 actors (0 live)", 0), 0u)
      << loop->Report().detail;
  EXPECT_FALSE(loop->Report().Counter("actors_met_ms").has_value());
  clock_.Advance(3.5);
  Hear(loop.get(), {"actor-0", "actor-1"});
  Tick(loop.get());
  // how long the session took to meet its actors (discovery and handshakes)
  EXPECT_EQ(loop->Report().Counter("actors_met_ms"), std::optional<uint64_t>(3500));
  const SampleRequest request = out_.requests.back();
  clock_.Advance(12);
  Hear(loop.get(), {"actor-0", "actor-1"});
  SendFrames(loop.get(), request, 0, 3);
  EXPECT_EQ(loop->Report().detail.rfind("round 0: 3 of 20 states in, asked 12 s ago", 0), 0u)
      << loop->Report().detail;
  SendRound(loop.get(), request);
  Tick(loop.get());
  clock_.Advance(40);
  EXPECT_EQ(loop->Report().detail.rfind("round 0: its 20 states are in; waiting 40 s for its "
                                        "feedback",
                                        0),
            0u)
      << loop->Report().detail;
}

// The node's participant was made again (its discovery stalled): the loop publishes again what
// the others need of it: in a round that asked, the policy and a new request of the round for
// the slots still missing states, each of its holder; in training, the policy with its rollout.
TEST_F(ClrvisLoopRecoveryTest, RepublishesWhatTheOthersNeedForANewParticipant) {
  options_.actors = 2;
  auto loop = Make();
  Hear(loop.get(), {"actor-0", "actor-1"});
  Tick(loop.get());
  const SampleRequest first = out_.requests.back();
  SendFrames(loop.get(), first, 0, 10);  // actor-0's slot is complete
  const size_t policies = out_.policies.size();
  ASSERT_TRUE(loop->Republish().ok());
  ASSERT_EQ(out_.requests.size(), 2u);
  const SampleRequest& again = out_.requests.back();
  EXPECT_EQ(again.round, first.round);
  EXPECT_GT(again.request, first.request);
  EXPECT_EQ(again.work, (std::vector<SampleWork>{{1, "actor-1"}}));
  EXPECT_EQ(out_.policies.size(), policies + 1);
  EXPECT_EQ(again.policy_version, out_.policies.back().version);
  SendFrames(loop.get(), again, 1, 10);
  loop->OnRanking(RankingOf(first));
  Tick(loop.get());  // the fit
  Tick(loop.get());  // the rollout
  ASSERT_EQ(loop->phase(), LoopPhase::kTraining);
  const size_t models = out_.reward_models.size();
  ASSERT_TRUE(loop->Republish().ok());
  EXPECT_EQ(out_.reward_models.size(), models + 1);
  EXPECT_EQ(out_.reward_models.back().version, 1u);
  EXPECT_FALSE(out_.policies.back().order.work.empty());  // the rollout, dealt again
}

// A round whose states are all in and whose feedback does not come (a node missed the frames:
// they are volatile) is asked again whole after learner.feedback_deadline_s, and again a
// deadline later; never while a person labels.
TEST_F(ClrvisLoopRecoveryTest, ARoundWhoseFeedbackIsLateIsAskedAgainWhole) {
  options_.learner.feedback_deadline_s = 60;
  for (const bool person : {false, true}) {
    options_.person_labels = person;
    options_.run_dir = Dir(person ? "person" : "simulated");
    out_ = RecordingOutputs();
    auto loop = Make();
    const SampleRequest first = AwaitFeedback(loop.get());
    for (int s = 0; s < 62; ++s) {
      clock_.Advance(1.0);
      Hear(loop.get(), {"actor-0"});
      Tick(loop.get());
    }
    if (person) {
      EXPECT_EQ(out_.requests.size(), 1u);  // only the person can end this wait
      EXPECT_EQ(loop->counters().reasked_rounds, 0u);
      continue;
    }
    ASSERT_EQ(out_.requests.size(), 2u);
    EXPECT_EQ(out_.requests.back().round, first.round);
    EXPECT_EQ(out_.requests.back().work.size(), first.work.size());  // every slot
    EXPECT_EQ(loop->counters().reasked_rounds, 1u);
    for (int s = 0; s < 62; ++s) {
      clock_.Advance(1.0);
      Hear(loop.get(), {"actor-0"});
      Tick(loop.get());
    }
    EXPECT_EQ(loop->counters().reasked_rounds, 2u);
    loop->OnRanking(RankingOf(first));
    Tick(loop.get());
    EXPECT_EQ(loop->phase(), LoopPhase::kTraining);
  }
}

// A frame reader that made a new participant after the round's frames went out missed them:
// the round is asked again whole at once (its feedback deadline would be minutes away), once
// for each new participant, and not for one made while the loop trained.
TEST_F(ClrvisLoopRecoveryTest, ARoundIsAskedAgainWholeWhenAFrameReaderStartsAgain) {
  auto loop = Make();
  Hear(loop.get(), {"actor-0"});
  NodeReport embedder;
  embedder.role = "embedder";
  embedder.node_id = "embedder";
  embedder.Add("discovery_restarts", 0);
  loop->OnNodeStatus(embedder);
  Tick(loop.get());
  const SampleRequest first = out_.requests.back();
  SendRound(loop.get(), first);
  Tick(loop.get());
  loop->OnNodeStatus(embedder);  // no new participant: nothing
  Tick(loop.get());
  ASSERT_EQ(out_.requests.size(), 1u);
  NodeReport again = embedder;
  again.counters.clear();
  again.Add("discovery_restarts", 1);
  loop->OnNodeStatus(again);
  Tick(loop.get());
  ASSERT_EQ(out_.requests.size(), 2u);
  EXPECT_EQ(out_.requests.back().round, first.round);
  EXPECT_EQ(out_.requests.back().work.size(), first.work.size());  // every slot
  EXPECT_EQ(loop->counters().reasked_rounds, 1u);
  loop->OnNodeStatus(again);  // the same participant heard again
  Tick(loop.get());
  EXPECT_EQ(out_.requests.size(), 2u);
  loop->OnRanking(RankingOf(first));
  Tick(loop.get());
  ASSERT_EQ(loop->phase(), LoopPhase::kTraining);
  NodeReport during = embedder;
  during.counters.clear();
  during.Add("discovery_restarts", 2);
  loop->OnNodeStatus(during);  // while training: no round to ask again
  Tick(loop.get());
  EXPECT_EQ(loop->counters().reasked_rounds, 1u);
}

// The node ids come from the network: the loop keeps the restarts of at most 64 frame readers,
// and statuses of further ids change nothing.
TEST_F(ClrvisLoopRecoveryTest, FrameReadersBeyondSixtyFourAreNotKept) {
  auto loop = Make();
  const SampleRequest first = AwaitFeedback(loop.get());
  for (int k = 0; k < 64; ++k) {
    NodeReport r;
    r.role = "labeler";
    r.node_id = "labeler-" + std::to_string(k);
    r.Add("discovery_restarts", 0);
    loop->OnNodeStatus(r);
  }
  NodeReport stranger;
  stranger.role = "embedder";
  stranger.node_id = "embedder-65";
  stranger.Add("discovery_restarts", 7);
  loop->OnNodeStatus(stranger);
  Tick(loop.get());
  EXPECT_EQ(out_.requests.size(), 1u);
  EXPECT_EQ(loop->counters().reasked_rounds, 0u);
}

TEST_F(ClrvisLoopRecoveryTest, AStalledRolloutIsAskedAgainFromWhereItsSlotGot) {
  auto loop = Make();
  GiveFeedback(loop.get());
  const RecordingOutputs::Policy before = out_.policies.back();
  loop->OnChunk(ChunkOf(before.version, 0, 0, 20));
  clock_.Advance(options_.learner.progress_deadline_s + 0.5);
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

// An update finished while no actor was live (the last ones went quiet with their chunks in
// flight): the next rollout is dealt to the first actor heard again — here actor-0 itself,
// restarted —, not left with the holders of the one before (their slots all done, so nothing
// was ever overdue: a run once waited for ever on it).
TEST_F(ClrvisLoopRecoveryTest, ARolloutDueWhileNoActorIsLiveGoesToTheNextOneHeard) {
  auto loop = Make();
  GiveFeedback(loop.get());
  const size_t published = out_.policies.size();
  clock_.Advance(options_.learner.actor_timeout_s + 0.5);  // actor-0 is not live any more
  SendRollout(loop.get());                                 // its chunks were on their way
  Tick(loop.get());
  EXPECT_EQ(loop->ppo().update(), 1);
  EXPECT_EQ(out_.policies.size(), published);  // no one to deal the next rollout to
  EXPECT_NE(loop->Report().detail.find("slot 0 not dealt"), std::string::npos)
      << loop->Report().detail;
  clock_.Advance(1.0);
  Hear(loop.get(), {"actor-0"});
  Tick(loop.get());
  ASSERT_EQ(out_.policies.size(), published + 1);
  const RecordingOutputs::Policy& next = out_.policies.back();
  ASSERT_FALSE(next.order.work.empty());
  for (const SlotWork& w : next.order.work) EXPECT_EQ(w.actor_id, "actor-0");
  SendRollout(loop.get());
  Tick(loop.get());
  EXPECT_EQ(loop->ppo().update(), 2);
}

}  // namespace
}  // namespace clrvis
