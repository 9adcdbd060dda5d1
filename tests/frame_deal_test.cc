// A labeler's frames between real secure participants (core/dds/gated_frames.h): from actors'
// writers under their own certificates, in any order with the learner's requests, it takes
// exactly the frames of the slots each actor was dealt under the certificate the request names.
// A second actor host's key (actor-host3, of the run's own keystore) can send neither another
// actor's frames nor frames of a slot no request gave its own actor. No actor status is read.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/dds/gated_frames.h"
#include "core/sampling.h"
#include "tests/secure_dds_fixture.h"
#include "tests/support/samples.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using Taken = std::vector<std::pair<std::string, uint64_t>>;  // actor id, state id

msg::LabelFrame FrameOf(const std::string& actor_id, uint64_t state_id) {
  msg::LabelFrame f = testing::SampleLabelFrame(state_id);
  f.round(static_cast<uint32_t>(PlaceOf(state_id).round));
  f.actor_id(actor_id);
  return f;
}

// as the learner deals: actor-0 is the identity "actor"'s, actor-9 "actor-host3"'s
msg::SampleRequest RequestOf(uint32_t round, uint64_t request,
                             const std::vector<std::pair<uint32_t, std::string>>& work) {
  msg::SampleRequest r = testing::SampleSampleRequest(round);
  r.request(request);
  std::vector<msg::SampleWork> w;
  for (const auto& [slot, actor] : work) {
    msg::SampleWork one;
    one.slot(slot);
    one.actor_id(actor);
    one.identity(actor == "actor-0" ? "actor" : "actor-host3");
    w.push_back(one);
  }
  r.work(w);
  return r;
}

TEST_F(SecureDdsTest, ALabelerTakesAnActorsFramesOfTheSlotsItWasDealtOnly) {
  const std::string partition = testing::UniquePartition();
  auto labeler = MakeOk("labeler", Keys(), partition);
  auto learner = MakeOk("learner", Keys(), partition);
  auto actor = MakeOk("actor", Keys(), partition);
  auto host3 = MakeOk("actor-host3", Keys(), partition);
  ASSERT_TRUE(labeler && learner && actor && host3);

  // the labeler's side, as labeler/labeler_node.cc wires it (its permissions grant the
  // requests it reads the deals from)
  auto frames = dds::Reader<msg::LabelFrame>::Create(labeler.get());
  auto requests = dds::Reader<msg::SampleRequest>::Create(labeler.get());
  ASSERT_TRUE(frames.ok() && requests.ok()) << requests.status().ToString();
  FrameGate<msg::LabelFrame> gate;
  Taken taken;
  dds::TakeLoop loop;
  ASSERT_TRUE(dds::AddGatedFrames(&loop, frames->get(), requests->get(), &gate,
                                  [&taken](const msg::LabelFrame& f) {
                                    taken.emplace_back(f.actor_id(), f.state_id());
                                  })
                  .ok());

  auto request = dds::Writer<msg::SampleRequest>::Create(learner.get());
  auto actor_frames = dds::Writer<msg::LabelFrame>::Create(actor.get());
  auto host3_frames = dds::Writer<msg::LabelFrame>::Create(host3.get());
  ASSERT_TRUE(request.ok() && actor_frames.ok() && host3_frames.ok());
  ASSERT_TRUE((*request)->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE((*actor_frames)->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE((*host3_frames)->WaitForReaders(1, 30s).ok());

  // the frames first (held: no request yet), then the request; DDS gives no order between
  // writers anyway
  ASSERT_TRUE((*actor_frames)->Write(FrameOf("actor-0", StateId(0, 0, 0))).ok());
  ASSERT_TRUE((*actor_frames)->Write(FrameOf("actor-0", StateId(0, 0, 1))).ok());
  ASSERT_TRUE((*actor_frames)->Write(FrameOf("actor-0", StateId(0, 1, 0))).ok());  // actor-9's
  ASSERT_TRUE((*host3_frames)->Write(FrameOf("actor-9", StateId(0, 1, 1))).ok());
  ASSERT_TRUE((*host3_frames)->Write(FrameOf("actor-9", StateId(0, 0, 2))).ok());  // actor-0's
  ASSERT_TRUE((*host3_frames)->Write(FrameOf("actor-0", StateId(0, 0, 3))).ok());  // not its id
  ASSERT_TRUE((*request)->Write(RequestOf(0, 1, {{0, "actor-0"}, {1, "actor-9"}})).ok());
  const auto poll_until = [&](const std::function<bool()>& done) {
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (!done() && std::chrono::steady_clock::now() < deadline) {
      (void)loop.WaitAndPoll(100ms);
    }
    std::sort(taken.begin(), taken.end());
    return done();
  };
  // taken: actor-0's frames of slot 0 and actor-9's of slot 1; refused: host3's frame as
  // actor-0; held: each actor's frame of the other's slot
  EXPECT_TRUE(
      poll_until([&] { return taken.size() >= 3 && gate.held() == 2 && gate.refused() >= 1; }));
  EXPECT_EQ(taken, (Taken{{"actor-0", StateId(0, 0, 0)},
                          {"actor-0", StateId(0, 0, 1)},
                          {"actor-9", StateId(0, 1, 1)}}));
  EXPECT_EQ(gate.refused(), 1u);

  // the round asked again, slot 1 to actor-0 as well (actor-9 was lost): its frame of slot 1
  // is its own now; actor-9's of slot 0 stays held
  ASSERT_TRUE((*request)->Write(RequestOf(0, 2, {{1, "actor-0"}})).ok());
  EXPECT_TRUE(poll_until([&] { return taken.size() >= 4; }));
  EXPECT_EQ(taken.size(), 4u);
  EXPECT_EQ(taken[2], (std::pair<std::string, uint64_t>{"actor-0", StateId(0, 1, 0)}));
  EXPECT_EQ(gate.held(), 1u);
  // round 2 asked: round 0 is over for the labeler, what it held of it refused
  ASSERT_TRUE((*request)->Write(RequestOf(2, 3, {{0, "actor-0"}})).ok());
  EXPECT_TRUE(poll_until([&] { return gate.held() == 0; }));
  EXPECT_EQ(gate.impersonations(), 1u);  // host3's frame as actor-0
  EXPECT_EQ(gate.foreign(), 1u);         // its frame of actor-0's slot
  EXPECT_EQ(taken.size(), 4u);
}

}  // namespace
}  // namespace clrvis
