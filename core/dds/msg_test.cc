// Every conversion between a plain value and its DDS message round-trips: what a node sends is
// what the other node's library gets. No participant: the conversions alone.
#include <gtest/gtest.h>

#include "core/dds/feedback_msg.h"
#include "core/dds/node_status_msg.h"
#include "core/dds/rollout_msg.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"

namespace clrvis {
namespace {

TEST(MsgTest, PolicyWeightsRoundTrip) {
  PolicySnapshot s;
  s.version = 7;
  s.env = "reacher";
  s.obs_dim = 3;
  s.act_dim = 2;
  s.hidden = {4};
  s.activation = nn::Activation::kTanh;
  s.obs_mean = {0.5, -1, 2};
  s.obs_var = {1, 2, 3};
  s.obs_count = 99.5;
  s.obs_clip = 5;
  s.params.assign(static_cast<size_t>(s.ActorSpec().NumParams() + 2), 0.25f);
  RolloutOrder order;
  order.seed = 41;
  SlotState start = FreshSlot(3);
  start.steps = 1000;
  start.episode = 20;
  start.episode_step = 7;
  start.started = true;
  start.physics = {0.25, -1.5, 3};
  start.rng_position = 12345;
  order.work = {{3, "actor-1", 128, start}, {0, "actor-0", 64, FreshSlot(0)}};
  const msg::PolicyWeights m = ToMessage(s, order);
  const RolloutOrder order_back = RolloutOf(m);
  EXPECT_EQ(order_back.seed, 41u);
  EXPECT_EQ(order_back.work, order.work);
  auto back = FromMessage(m);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->version, 7u);
  EXPECT_EQ(back->env, "reacher");
  EXPECT_EQ(back->hidden, s.hidden);
  EXPECT_EQ(back->obs_mean, s.obs_mean);
  EXPECT_EQ(back->obs_var, s.obs_var);
  EXPECT_EQ(back->obs_count, 99.5);
  EXPECT_EQ(back->obs_clip, 5);
  EXPECT_EQ(back->params, s.params);
  msg::PolicyWeights bad = m;
  bad.activation("sigmoid");
  EXPECT_FALSE(FromMessage(bad).ok());
  bad = m;
  bad.hidden({1u << 31});
  EXPECT_FALSE(FromMessage(bad).ok());
}

TEST(MsgTest, RewardModelWeightsRoundTrip) {
  RewardNetWeights w;
  w.version = 4;
  w.round = 2;
  w.spec = {3, {5}, 1, nn::Activation::kRelu};
  w.params.assign(static_cast<size_t>(w.spec.NumParams()), -0.5f);
  w.input_mean = {1, 2, 3};
  w.input_std = {1, 1, 2};
  const msg::RewardModelWeights m = ToMessage(w);
  EXPECT_EQ(m.round(), 2u);
  auto back = FromMessage(m);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->version, 4u);
  EXPECT_EQ(back->round, 2u);
  EXPECT_EQ(back->spec.hidden, w.spec.hidden);
  EXPECT_EQ(back->spec.activation, w.spec.activation);
  EXPECT_EQ(back->params, w.params);
  EXPECT_EQ(back->input_std, w.input_std);
  msg::RewardModelWeights bad = m;
  bad.input_mean().pop_back();
  EXPECT_FALSE(FromMessage(bad).ok());
  // an ensemble's other members travel after the first; a torn member or too many are refused
  w.member_params.assign(2 * w.params.size(), 0.25f);
  auto members = FromMessage(ToMessage(w));
  ASSERT_TRUE(members.ok()) << members.status().ToString();
  EXPECT_EQ(members->members(), 3);
  EXPECT_EQ(members->member_params, w.member_params);
  msg::RewardModelWeights torn = ToMessage(w);
  torn.member_params().pop_back();
  EXPECT_FALSE(FromMessage(torn).ok());
  w.member_params.assign(RewardNetWeights::kMaxMembers * w.params.size(), 0.25f);
  EXPECT_FALSE(FromMessage(ToMessage(w)).ok());
}

TEST(MsgTest, RolloutChunkRoundTrip) {
  RolloutChunk c;
  c.actor_id = "actor-1";
  c.slot = 2;
  c.first_step = 500;
  c.episode_step = 17;
  c.policy_version = 9;
  c.sequence_number = 33;
  c.Reserve(2, 2, 1);
  const double obs[2] = {1, 2}, next[2] = {3, 4}, action[1] = {0.5};
  c.Append(obs, next, action, -0.5, false, false, 0.25);
  c.Append(next, obs, action, -1.5, true, false, -0.25);
  c.end = FreshSlot(2);
  c.end.steps = 502;
  c.end.episode = 1;
  c.end.started = true;
  c.end.physics = {1, 2, 3};
  c.end.rng_position = 9;
  const RolloutChunk back = FromMessage(ToMessage(c));
  EXPECT_EQ(back.actor_id, c.actor_id);
  EXPECT_EQ(back.slot, 2u);
  EXPECT_EQ(back.first_step, 500u);
  EXPECT_EQ(back.end, c.end);
  EXPECT_EQ(back.episode_step, 17u);
  EXPECT_EQ(back.policy_version, 9u);
  EXPECT_EQ(back.sequence_number, 33u);
  EXPECT_EQ(back.obs_dim, 2);
  EXPECT_EQ(back.act_dim, 1);
  EXPECT_EQ(back.steps, 2);
  EXPECT_EQ(back.obs, c.obs);
  EXPECT_EQ(back.next_obs, c.next_obs);
  EXPECT_EQ(back.actions, c.actions);
  EXPECT_EQ(back.log_probs, c.log_probs);
  EXPECT_EQ(back.terminated, c.terminated);
  EXPECT_EQ(back.truncated, c.truncated);
  EXPECT_EQ(back.oracle_rewards, c.oracle_rewards);
  EXPECT_TRUE(back.Validate(2, 1).ok());
}

TEST(MsgTest, SampleRequestAndLabelFrameRoundTrip) {
  SampleRequest r;
  r.round = 3;
  r.request = (uint64_t{2} << 32) + 1;
  r.states_wanted = 2000;
  r.slots = 4;
  r.policy_version = 12;
  r.seed = 77;
  r.mixed_policy = false;
  r.states_per_episode = 10;
  r.work = {{0, "actor-0"}, {1, "actor-1"}, {3, "actor-0"}};
  r.frame_readers = 3;
  r.reward_model_version = 2;
  r.random_policy = true;
  const SampleRequest rb = FromMessage(ToMessage(r));
  EXPECT_EQ(rb.round, 3u);
  EXPECT_EQ(rb.request, r.request);
  EXPECT_EQ(rb.states_wanted, 2000u);
  EXPECT_EQ(rb.slots, 4u);
  EXPECT_EQ(rb.policy_version, 12u);
  EXPECT_EQ(rb.seed, 77u);
  EXPECT_FALSE(rb.mixed_policy);
  EXPECT_EQ(rb.states_per_episode, 10u);
  EXPECT_EQ(rb.work, r.work);
  EXPECT_EQ(rb.frame_readers, 3u);
  EXPECT_EQ(rb.reward_model_version, 2u);
  EXPECT_TRUE(rb.random_policy);

  LabelFrame f;
  f.round = 3;
  f.state_id = (uint64_t{3} << 40) + 5;
  f.actor_id = "actor-1";
  f.state = {0.5f, -2.f};
  f.width = 100;
  f.height = 100;
  f.image_png = {137, 80, 78, 71};
  f.oracle_reward = -0.125;
  const LabelFrame fb = FromMessage(ToMessage(f));
  EXPECT_EQ(fb.round, 3u);
  EXPECT_EQ(fb.state_id, f.state_id);
  EXPECT_EQ(fb.actor_id, f.actor_id);
  EXPECT_EQ(fb.state, f.state);
  EXPECT_EQ(fb.width, 100);
  EXPECT_EQ(fb.height, 100);
  EXPECT_EQ(fb.image_png, f.image_png);
  EXPECT_EQ(fb.oracle_reward, -0.125);
}

TEST(MsgTest, FeedbackRoundTrip) {
  ClusterRanking r;
  r.round = 2;
  r.labeler_id = "simulated-0";
  r.labeler_kind = "simulated";
  r.clusters = {{1, 2}, {3}};
  r.human_seconds = 75;
  const ClusterRanking rb = FromMessage(ToMessage(r));
  EXPECT_EQ(rb.round, 2u);
  EXPECT_EQ(rb.labeler_id, r.labeler_id);
  EXPECT_EQ(rb.labeler_kind, r.labeler_kind);
  EXPECT_EQ(rb.clusters, r.clusters);
  EXPECT_EQ(rb.human_seconds, 75);

  ComparisonSet c;
  c.round = 1;
  c.labeler_id = "drlhp-0";
  c.pairs = {{1, 2, 1.f}, {3, 4, 0.5f}};
  c.human_seconds = 6;
  const ComparisonSet cb = FromMessage(ToMessage(c));
  EXPECT_EQ(cb.round, 1u);
  EXPECT_EQ(cb.labeler_id, c.labeler_id);
  ASSERT_EQ(cb.pairs.size(), 2u);
  EXPECT_EQ(cb.pairs[1].first, 3u);
  EXPECT_EQ(cb.pairs[1].second, 4u);
  EXPECT_EQ(cb.pairs[1].preference, 0.5f);
  EXPECT_EQ(cb.human_seconds, 6);
}

TEST(MsgTest, NodeStatusRoundTrip) {
  NodeReport r;
  r.role = "actor";
  r.node_id = "actor-2";
  r.round = 5;
  r.health = Health::kDegraded;
  r.detail = "slow";
  r.Add("envs", 4);
  r.Add("steps", 123456789012ull);
  const NodeReport back = FromMessage(ToMessage(r));
  EXPECT_EQ(back.role, "actor");
  EXPECT_EQ(back.node_id, "actor-2");
  EXPECT_EQ(back.round, 5u);
  EXPECT_EQ(back.health, Health::kDegraded);
  EXPECT_EQ(back.detail, "slow");
  EXPECT_EQ(back.counters, r.counters);
}

}  // namespace
}  // namespace clrvis
