#include "tests/support/samples.h"

#include <random>

namespace clrvis::testing {
namespace {

std::vector<float> Floats(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> d(0.f, 1.f);
  std::vector<float> v(n);
  for (auto& x : v) x = d(rng);
  return v;
}

}  // namespace

msg::PolicyWeights SamplePolicyWeights(uint64_t version, size_t params) {
  msg::PolicyWeights m;
  m.version(version);
  m.env("reacher");
  m.obs_dim(11);
  m.act_dim(2);
  m.hidden({64, 64});
  m.activation("tanh");
  m.obs_norm().mean(std::vector<double>(11, 0.25));
  m.obs_norm().var(std::vector<double>(11, 2.0));
  m.obs_norm().count(1234.5);
  m.obs_norm().clip(10.0);
  m.params(Floats(params, version));
  m.seed(5);
  for (uint32_t k = 0; k < 4; ++k) {
    msg::SlotWork w;
    w.slot(k);
    w.actor_id("actor-" + std::to_string(k % 2));
    w.steps(512);
    w.start().slot(k);
    w.start().steps(4096);
    w.start().episode(81);
    w.start().episode_step(46);
    w.start().started(true);
    w.start().physics(std::vector<double>(17, 0.5));
    w.start().rng_position(8192);
    m.rollout().push_back(w);
  }
  return m;
}

msg::RewardModelWeights SampleRewardModelWeights(uint64_t version) {
  msg::RewardModelWeights m;
  m.version(version);
  m.round(3);
  m.obs_dim(17);
  m.hidden({256, 256});
  m.activation("relu");
  m.params(Floats(17 * 256 + 256 + 256 * 256 + 256 + 257, version + 7));
  return m;
}

msg::RolloutChunk SampleRolloutChunk(uint64_t sequence_number) {
  msg::RolloutChunk m;
  const uint32_t steps = 512, obs = 11, act = 2;
  m.actor_id("actor-3");
  m.slot(1);
  m.first_step(1024);
  m.episode_step(24);
  m.policy_version(9);
  m.sequence_number(sequence_number);
  m.obs_dim(obs);
  m.act_dim(act);
  m.steps(steps);
  m.obs(Floats(steps * obs, 1));
  m.next_obs(Floats(steps * obs, 2));
  m.actions(Floats(steps * act, 3));
  m.log_probs(Floats(steps, 4));
  m.terminated(std::vector<uint8_t>(steps, 0));
  std::vector<uint8_t> truncated(steps, 0);
  for (uint32_t i = 49; i < steps; i += 50) truncated[i] = 1;
  m.truncated(truncated);
  m.oracle_rewards(Floats(steps, 5));
  m.end().slot(1);
  m.end().steps(1024 + steps);
  m.end().episode(30);
  m.end().episode_step(36);
  m.end().started(true);
  m.end().physics(std::vector<double>(17, 0.25));
  m.end().rng_position(3072);
  return m;
}

msg::SampleRequest SampleSampleRequest(uint32_t round) {
  msg::SampleRequest m;
  m.round(round);
  m.request((uint64_t{1} << 32) + round);
  m.states_wanted(2000);
  m.slots(4);
  m.policy_version(12);
  m.seed(99);
  m.mixed_policy(true);
  m.states_per_episode(10);
  for (uint32_t k = 0; k < 4; ++k) {
    msg::SampleWork w;
    w.slot(k);
    w.actor_id("actor-" + std::to_string(k % 2));
    m.work().push_back(w);
  }
  m.reward_model_version(round);
  return m;
}

msg::LabelFrame SampleLabelFrame(uint64_t state_id) {
  msg::LabelFrame m;
  m.round(2);
  m.state_id(state_id);
  m.actor_id("actor-1");
  m.state(Floats(17, state_id));
  m.width(100);
  m.height(100);
  std::vector<uint8_t> image(30000);
  for (size_t i = 0; i < image.size(); ++i)
    image[i] = static_cast<uint8_t>((i * 31 + state_id) & 0xff);
  m.image_png(image);
  m.oracle_reward(-0.125);
  return m;
}

msg::StateMap SampleStateMap(uint32_t round) {
  msg::StateMap m;
  m.round(round);
  m.reward_model_version(4);
  std::vector<uint64_t> ids(2000);
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = 1000000 + i;
  m.state_ids(ids);
  m.xy(Floats(4000, round));
  return m;
}

msg::ClusterRanking SampleClusterRanking(uint32_t round) {
  msg::ClusterRanking m;
  m.round(round);
  m.labeler_id("labeler-0");
  m.labeler_kind("simulated");
  for (uint64_t c = 0; c < 5; ++c) {
    msg::RankedCluster cluster;
    std::vector<uint64_t> ids;
    for (uint64_t i = 0; i < 20 + c; ++i) ids.push_back(c * 100 + i);
    cluster.state_ids(ids);
    m.clusters().push_back(cluster);
  }
  m.human_seconds(42.5);
  return m;
}

msg::Comparisons SampleComparisons(uint32_t round) {
  msg::Comparisons m;
  m.round(round);
  m.labeler_id("drlhp-0");
  for (uint64_t i = 0; i < 50; ++i) {
    msg::Comparison c;
    c.first(2 * i);
    c.second(2 * i + 1);
    c.preference(i % 3 == 0 ? 0.5f : static_cast<float>(i % 2));
    m.pairs().push_back(c);
  }
  m.human_seconds(150.0);
  return m;
}

msg::NodeStatus SampleNodeStatus(uint32_t round) {
  msg::NodeStatus m;
  m.role("actor");
  m.node_id("actor-0");
  m.round(round);
  m.health(msg::HEALTH_OK);
  m.detail("stepping");
  for (uint64_t i = 0; i < 3; ++i) {
    msg::Counter c;
    c.name("counter" + std::to_string(i));
    c.value(i * 1000);
    m.counters().push_back(c);
  }
  return m;
}

}  // namespace clrvis::testing
