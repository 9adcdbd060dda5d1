// libFuzzer target for what a hostile participant can publish: any bytes are read as a sequence
// of samples, each `topic byte, length (2 bytes, little-endian), CDR bytes` (the serialized
// payload a DataReader gets: encapsulation, then the sample), deserialized as Fast DDS's
// reader does (Fast CDR; a payload it refuses is dropped), then taken the way the node that
// reads the topic takes it:
//   - RolloutChunk, LabelFrame, ClusterRanking, Comparisons, NodeStatus: converted and handed
//     to a CLRVis loop (learner/clrvis_loop.h) as the learner node does, the loop ticked after
//     each; the loop is fresh for every input, in its first round's feedback phase, with a
//     run folder of its own (its dataset, logs and checkpoints are written as in a run);
//   - PolicyWeights: converted and validated as an actor does, and if accepted, acted with
//     (SnapshotPolicy: normalise, forward, the mean action);
//   - RewardModelWeights: converted and validated as the embedder does, and if accepted, a net
//     of their shape predicts and embeds a state;
//   - SampleRequest and LabelFrame, also as the embedder takes them: a round opened in its
//     frame collector (embedder/round_collector.h), each frame offered to it (the PNG decoded).
// A crash, a sanitizer report, an exception, a leak or a timeout is a finding; a refused
// sample is the expected answer.
#include <fastcdr/Cdr.h>
#include <fastcdr/exceptions/Exception.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/clock.h"
#include "core/dds/feedback_msg.h"
#include "core/dds/node_status_msg.h"
#include "core/dds/rollout_msg.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"
#include "core/nn/policy_snapshot.h"
#include "core/nn/reward_net.h"
#include "embedder/round_collector.h"
#include "learner/clrvis_loop.h"
#include "tests/fuzz/fuzz_run.h"

namespace clrvis {
namespace {

using namespace fuzz;

template <typename Message>
bool Deserialize(const uint8_t* data, size_t size, Message* out) {
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<uint8_t*>(data)), size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    out->deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;  // Fast DDS's reader drops it
  }
  return true;
}

void Act(const msg::PolicyWeights& m) {
  StatusOr<PolicySnapshot> snapshot = FromMessage(m);
  if (!snapshot.ok()) return;
  (void)RolloutOf(m);
  SnapshotPolicy policy(*snapshot);
  std::vector<double> obs(static_cast<size_t>(snapshot->obs_dim), 0.5);
  std::vector<double> action(static_cast<size_t>(snapshot->act_dim));
  policy.Mean(obs.data(), action.data());
}

void Predict(const msg::RewardModelWeights& m) {
  StatusOr<RewardNetWeights> weights = FromMessage(m);
  if (!weights.ok()) return;
  StatusOr<std::unique_ptr<RewardNet>> net = RewardNet::FromWeights(*weights);
  if (!net.ok()) std::abort();  // validated weights are a net's
  nn::MatX<float> states = nn::MatX<float>::Constant((*net)->obs_dim(), 2, 0.25f);
  nn::VecX<float> rewards;
  nn::MatX<float> embedding;
  (*net)->Predict(states, &rewards);
  (*net)->Embed(states, &embedding);
}

}  // namespace
}  // namespace clrvis

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace clrvis;
  using namespace clrvis::fuzz;
  // the loop's progress lines would cost more than the loop (its refusals still go to stderr)
  static FILE* const quiet = std::freopen("/dev/null", "w", stdout);
  (void)quiet;
  static const std::string base = [] {
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp != nullptr ? tmp : "/tmp") + "/dds_message_fuzz." +
           std::to_string(getpid());
  }();
  // a fresh run folder each input: nothing of one input reaches the next
  FreshFolder(base);
  ManualClock clock;
  NoOutputs outputs;
  StatusOr<std::unique_ptr<ClrvisLoop>> created =
      ClrvisLoop::Create(RunOptions(base), &clock, &outputs);
  if (!created.ok()) std::abort();
  ClrvisLoop& loop = **created;
  RoundCollector collector(kImageSize, 11, std::chrono::milliseconds(0), 0);
  loop.OnActorStatus("actor-0");
  if (!loop.Start().ok() || !loop.Tick().ok()) std::abort();  // the round's states are asked for
  size_t at = 0;
  while (at + 3 <= size) {
    const uint8_t topic = data[at] % kTopics;
    const size_t length =
        std::min<size_t>(data[at + 1] | (size_t{data[at + 2]} << 8), size - at - 3);
    const uint8_t* sample = data + at + 3;
    at += 3 + length;
    switch (topic) {
      case kChunk: {
        msg::RolloutChunk m;
        if (Deserialize(sample, length, &m)) loop.OnChunk(FromMessage(m));
        break;
      }
      case kFrame: {
        msg::LabelFrame m;
        if (Deserialize(sample, length, &m)) {
          loop.OnFrame(FromMessage(m));
          (void)collector.Add(m.round(), m.state_id(), m.state(), m.image_png(), m.oracle_reward());
        }
        break;
      }
      case kRanking: {
        msg::ClusterRanking m;
        if (Deserialize(sample, length, &m)) loop.OnRanking(FromMessage(m));
        break;
      }
      case kComparisons: {
        msg::Comparisons m;
        if (Deserialize(sample, length, &m)) loop.OnComparisons(FromMessage(m));
        break;
      }
      case kStatus: {
        msg::NodeStatus m;
        if (Deserialize(sample, length, &m)) {
          const NodeReport report = FromMessage(m);
          if (report.role == "actor") loop.OnActorStatus(report.node_id);
        }
        break;
      }
      case kPolicy: {
        msg::PolicyWeights m;
        if (Deserialize(sample, length, &m)) Act(m);
        break;
      }
      case kRequest: {
        msg::SampleRequest m;
        if (Deserialize(sample, length, &m)) {
          collector.Open(m.round(), m.states_wanted(), m.slots(), RoundCollector::Clock::now());
        }
        break;
      }
      case kRewardModel: {
        msg::RewardModelWeights m;
        if (Deserialize(sample, length, &m)) Predict(m);
        break;
      }
    }
    clock.Advance(0.05);
    // a loop that stops on its input (a write that failed) is a finding: nothing a sample says
    // may make the learner fail
    if (Status s = loop.Tick(); !s.ok()) {
      std::fprintf(stderr, "the loop stopped: %s\n", s.ToString().c_str());
      std::abort();
    }
  }
  return 0;
}
