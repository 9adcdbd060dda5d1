// Writes the DDS message fuzzer's seed corpus (tests/fuzz/dds_message_fuzz.cc): inputs of
// well-formed samples, serialized as a DataWriter does (Fast CDR with its encapsulation), for
// the fuzzer's run: an actor's status, the four frames of round 0 and a ranking of them (the
// loop fits its reward model and trains), a rollout chunk of its first policy, DRLHP
// comparisons, PolicyWeights and RewardModelWeights an actor and the embedder accept.
// Usage: dds_fuzz_seeds DIR
#include <fastcdr/Cdr.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/dds/feedback_msg.h"
#include "core/dds/node_status_msg.h"
#include "core/dds/rollout_msg.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"
#include "core/image.h"
#include "core/nn/reward_net.h"
#include "core/sampling.h"
#include "tests/fuzz/fuzz_run.h"

namespace clrvis {
namespace {

using namespace fuzz;

// one sample as the fuzzer reads it: topic, length (2 bytes, little-endian), CDR payload
template <typename Message>
std::string Record(Topic topic, const Message& m) {
  std::vector<char> buffer(Message::getCdrSerializedSize(m) + 64);
  eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  m.serialize(cdr);
  const size_t n = cdr.getSerializedDataLength();
  if (n > 0xffff) std::abort();
  return std::string{static_cast<char>(topic), static_cast<char>(n & 0xff),
                     static_cast<char>(n >> 8)} +
         std::string(buffer.data(), n);
}

msg::NodeStatus ActorStatus() {
  NodeReport r;
  r.role = "actor";
  r.node_id = "actor-0";
  r.Add("steps", 16);
  return ToMessage(r);
}

std::vector<uint64_t> RoundIds() {
  std::vector<uint64_t> ids;
  for (uint32_t k = 0; k < 4; ++k) ids.push_back(StateId(0, 0, k));
  return ids;
}

std::string Round() {
  std::string out = Record(kStatus, ActorStatus());
  SampleRequest request;  // as the embedder hears it
  request.round = 0;
  request.request = 1;
  request.states_wanted = 4;
  request.slots = 1;
  request.work = {{0, "actor-0"}};
  out += Record(kRequest, ToMessage(request));
  const std::vector<uint64_t> ids = RoundIds();
  for (size_t k = 0; k < ids.size(); ++k) {
    LabelFrame f;
    f.round = 0;
    f.state_id = ids[k];
    f.actor_id = "actor-0";
    f.state = std::vector<float>(11, 0.1f * static_cast<float>(k));
    f.oracle_reward = -static_cast<double>(k);
    Image image{kImageSize, kImageSize, std::vector<uint8_t>(kImageSize * kImageSize * 3)};
    for (size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = static_cast<uint8_t>(i + 40 * k);
    f.width = f.height = kImageSize;
    f.image_png = *EncodePng(image);
    out += Record(kFrame, ToMessage(f));
  }
  ClusterRanking r;
  r.round = 0;
  r.labeler_id = "simulated-0";
  r.labeler_kind = "simulated";
  r.human_seconds = 45;
  r.clusters = {{ids[3], ids[2]}, {ids[1], ids[0]}};
  out += Record(kRanking, ToMessage(r));
  return out;
}

std::string Chunk() {
  RolloutChunk c;
  c.actor_id = "actor-0";
  c.policy_version = (uint64_t{1} << 32) + 1;
  c.slot = 0;
  c.first_step = 0;
  c.obs_dim = 11;
  c.act_dim = 2;
  const int steps = 16;
  c.steps = steps;
  c.obs.assign(11 * steps, 0.f);
  c.next_obs.assign(11 * steps, 0.f);
  c.actions.assign(2 * steps, 0.f);
  c.log_probs.assign(steps, -1.f);
  c.terminated.assign(steps, 0);
  c.truncated.assign(steps, 0);
  c.oracle_rewards.assign(steps, -0.5f);
  c.end.slot = 0;
  c.end.steps = steps;
  c.end.episode = 1;
  c.end.episode_step = steps;
  c.end.started = true;
  return Record(kChunk, ToMessage(c));
}

std::string Comparisons() {
  ComparisonSet set;
  set.round = 0;
  set.labeler_id = "drlhp-0";
  set.human_seconds = 3;
  const std::vector<uint64_t> ids = RoundIds();
  set.pairs = {{ids[0], ids[1], 1.f}, {ids[2], ids[3], 0.5f}};
  return Record(kComparisons, ToMessage(set));
}

std::string Policy() {
  PolicySnapshot p;
  p.version = (uint64_t{1} << 32) + 1;
  p.env = "reacher";
  p.obs_dim = 11;
  p.act_dim = 2;
  p.hidden = {4};
  p.obs_mean.assign(11, 0.0);
  p.obs_var.assign(11, 1.0);
  p.obs_count = 16;
  p.params.assign(static_cast<size_t>(p.ActorSpec().NumParams()) + 2, 0.01f);
  if (!p.Validate().ok()) std::abort();
  return Record(kPolicy, ToMessage(p));
}

std::string RewardModelWeightsSeed() {
  RewardNet net(nn::MlpSpec{11, {4}, 1, nn::Activation::kTanh});
  return Record(kRewardModel, ToMessage(net.Weights(1, 0)));
}

}  // namespace
}  // namespace clrvis

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: dds_fuzz_seeds DIR\n"), 2;
  using namespace clrvis;
  const std::string dir = argv[1];
  const std::vector<std::pair<std::string, std::string>> seeds = {
      {"round", Round()},
      {"round_then_chunk", Round() + Chunk()},
      {"comparisons", Record(kStatus, ActorStatus()) + Comparisons()},
      {"policy", Policy()},
      {"reward_model", RewardModelWeightsSeed()},
  };
  for (const auto& [name, bytes] : seeds) {
    std::ofstream(dir + "/" + name + ".bin", std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  return 0;
}
