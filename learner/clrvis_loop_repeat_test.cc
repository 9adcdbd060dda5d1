// The property the CLRVis loop's results rest on, with a simulated world whose actors answer as
// the real ones do (frames and rows that are functions of their ids and slots alone): the
// run's files are the same bytes however the work is dealt, whichever actor dies or sits on its
// work while its status still comes, and wherever the learner is killed and resumed.
#include "learner/clrvis_loop_test_fixture.h"

namespace clrvis {
namespace {

// A world around a loop: actors that answer what the loop publishes with frames and rows that
// are functions of state ids and slots alone (as the real actors' are: core/rollout_slot.h),
// in chunks of `chunk_rows`, and a labeler that ranks every round it is asked for. What they
// send arrives `per_tick` messages a tick (what was sent to a learner that died arrives at the
// next one, as DDS samples in flight would). An actor in `dead` is not heard and sends nothing
// more; one in `stuck` is heard and takes work, but sends nothing of what it takes from then on.
struct World {
  std::vector<std::string> actors = {"actor-0", "actor-1"};
  std::set<std::string> dead, stuck;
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
        if (stuck.count(w.actor_id) != 0) continue;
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
        if (stuck.count(w.actor_id) != 0) continue;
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
    options_.learner.progress_deadline_s = 2;
  }
  // A whole run in `dir` with `world`; `kill_at` > 0: the learner is dropped without a word at
  // that tick (as by SIGKILL: only what it made durable stays) and resumed. `lose` > 0: actor-1
  // dies at that tick; `stick` > 0: actor-1 sits on its work from that tick (its status still
  // comes). Returns the run's files.
  std::string Run(const std::string& name, World world, int kill_at = 0, int lose = 0,
                  int stick = 0) {
    options_.run_dir = Dir(name);
    auto out = std::make_unique<RecordingOutputs>();
    auto loop = Make(false, out.get());
    EXPECT_TRUE(loop->Start().ok());
    for (int tick = 1; tick < 2000 && !loop->done(); ++tick) {
      if (tick == lose) world.dead.insert("actor-1");
      if (tick == stick) world.stuck.insert("actor-1");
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
      const NodeReport report = loop->Report();
      if (report.health == Health::kDegraded &&
          report.Counter(std::string(kSuspectCounterPrefix) + "actor-1").has_value()) {
        ++degraded_ticks_;
      }
    }
    overdue_ = loop->counters().overdue_actors;
    EXPECT_TRUE(loop->done()) << name;
    return RunBytes(options_.run_dir);
  }
  int ticks_ = 0;           // of the last run
  uint64_t overdue_ = 0;    // its learner's overdue_actors (of its last session)
  int degraded_ticks_ = 0;  // ticks it said it was degraded with actor-1 suspect (all runs)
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

// A live actor that never delivers: its slots (sample and rollout) go to the other after the
// progress deadline, it stays suspect (the learner degraded, naming it), and the run ends with
// the undisturbed run's bytes. Before liveness by progress this run never ended.
TEST_F(RepeatableLoopTest, WhicheverActorSitsOnItsWork) {
  const std::string a = Run("a", World());
  const int ticks = ticks_;
  ASSERT_GT(ticks, 20);
  for (int stick : {1, ticks / 4, ticks / 2, ticks - 2}) {
    degraded_ticks_ = 0;
    EXPECT_EQ(Run("stick" + std::to_string(stick), World(), 0, 0, stick), a)
        << "stuck from tick " << stick;
    if (stick < ticks / 2) {  // it held work after it stuck
      EXPECT_GT(overdue_, 0u) << "stuck from tick " << stick;
      EXPECT_GT(degraded_ticks_, 0) << "stuck from tick " << stick;
    }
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
