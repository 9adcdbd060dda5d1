// Nodes tested from the committed captures (tests/data/captures, made by
// tests/data/make_captures.sh from a real run of tests/data/captures/reacher.yaml): each test
// starts one real node process with that run's config and feeds it the recorded traffic with
// `clrvis replay`, nothing else of the system running.
//  - a learner fed the rounds' frames and rankings fits the reward model the live learner fitted,
//    bit for bit, run after run;
//  - an embedder fed the rounds' requests, frames and reward models builds the maps the live
//    embedder built, bit for bit (round 1's joins the reward model's embedding);
//  - no leakage: a learner fed the rollout chunks with every oracle reward scrambled (and the
//    frames' too) trains exactly the policy it trains on the chunks as recorded.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <thread>

#include "core/build_info.h"
#include "core/dds/endpoint.h"
#include "core/mcap/mcap.h"
#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

const std::string kCaptures = std::string(CLRVIS_SOURCE_DIR) + "/tests/data/captures/";
const std::string kConfig = kCaptures + "reacher.yaml";

template <typename T>
T Decode(const std::string& bytes) {
  typename dds::TopicTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  T sample;
  EXPECT_TRUE(type.deserialize(&payload, &sample)) << dds::TopicTraits<T>::kName;
  return sample;
}

template <typename T>
std::string Encode(T sample) {
  typename dds::TopicTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

// A capture's messages with their channel's topic, in log-time order.
struct Recorded {
  std::string topic;
  mcap::Message message;
};
struct Capture {
  std::vector<Recorded> messages;
  uint64_t first_log_time = 0;
  std::map<uint16_t, mcap::Channel> channels;
  std::map<uint16_t, mcap::Schema> schemas;

  template <typename T>
  std::vector<std::pair<double, T>> Samples() const {  // (seconds after the first message, T)
    std::vector<std::pair<double, T>> out;
    for (const Recorded& r : messages) {
      if (r.topic == dds::TopicTraits<T>::kName) {
        out.emplace_back((r.message.log_time - first_log_time) / 1e9, Decode<T>(r.message.data));
      }
    }
    return out;
  }
};

Capture Load(const std::string& name) {
  Capture c;
  auto r = mcap::McapReader::Open(kCaptures + name);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  if (!r.ok()) return c;
  c.channels = (*r)->channels();
  c.schemas = (*r)->schemas();
  EXPECT_TRUE((*r)->ReadMessages([&](const mcap::Message& m) {
                    c.messages.push_back({c.channels.at(m.channel_id).topic, m});
                    return true;
                  })
                  .ok());
  std::stable_sort(c.messages.begin(), c.messages.end(), [](const Recorded& a, const Recorded& b) {
    return a.message.log_time < b.message.log_time;
  });
  if (!c.messages.empty()) c.first_log_time = c.messages.front().message.log_time;
  return c;
}

// Writes `messages` (topics of `from`'s channels) as a new capture.
void Write(const std::string& path, const Capture& from, const std::vector<Recorded>& messages) {
  auto w = mcap::McapWriter::Open(path);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  std::map<std::string, uint16_t> channel;
  std::map<uint16_t, uint16_t> schema;
  for (const auto& [id, c] : from.channels) {
    const mcap::Schema& s = from.schemas.at(c.schema_id);
    if (schema.count(c.schema_id) == 0) {
      schema[c.schema_id] = *(*w)->AddSchema(s.name, s.encoding, s.data);
    }
    channel[c.topic] =
        *(*w)->AddChannel(c.topic, schema[c.schema_id], c.message_encoding, c.metadata);
  }
  for (Recorded r : messages) {
    r.message.channel_id = channel.at(r.topic);
    ASSERT_TRUE((*w)->Write(r.message).ok());
  }
  ASSERT_TRUE((*w)->Close().ok());
}

std::string Seconds(double s) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.9f", s);
  return text;
}

class CaptureReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = testing::UniqueDomainId() + 41;
    base_ = ::testing::TempDir() + "/capture_replay_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
    dds::ParticipantOptions o;
    o.domain_id = domain_;
    o.partition = testing::UniquePartition();
    participant_ = std::move(dds::Participant::Create(o)).value();
    std::ifstream in(kCaptures + "build.txt");
    std::getline(in, recorded_flavour_);
    recording_build_ = recorded_flavour_ == ThisBuild().Flavour();
  }
  // `clrvis NODE --config reacher.yaml` on this test's domain and partition
  ChildProcess StartNode(const std::string& node, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {testing::BuiltProgram("deploy/clrvis"),
                                     node,
                                     "--config",
                                     kConfig,
                                     "--domain",
                                     std::to_string(domain_),
                                     "--partition",
                                     testing::UniquePartition()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = testing::StartProcess(argv);
    EXPECT_TRUE(p.has_value());
    return std::move(*p);
  }
  // `clrvis replay FILE --as-fast-as-possible ARGS`, to its end
  void Replay(const std::string& file, std::vector<std::string> args) {
    std::vector<std::string> argv = {testing::BuiltProgram("deploy/clrvis"),
                                     "replay",
                                     file,
                                     "--as-fast-as-possible",
                                     "--domain",
                                     std::to_string(domain_),
                                     "--partition",
                                     testing::UniquePartition()};
    argv.insert(argv.end(), args.begin(), args.end());
    auto p = testing::StartProcess(argv);
    ASSERT_TRUE(p.has_value());
    ASSERT_EQ(p->Wait(120s), std::optional<int>(0)) << "replay of " << file;
  }

  // `messages` (of `from`'s channels) written as base_/NAME.mcap and replayed
  void ReplayMessages(const std::string& name, const Capture& from,
                      const std::vector<Recorded>& messages) {
    ASSERT_FALSE(messages.empty()) << name;
    std::string topics;
    for (const Recorded& r : messages) {
      if (topics.find(r.topic) == std::string::npos)
        topics += (topics.empty() ? "" : ",") + r.topic;
    }
    Write(base_ + "/" + name + ".mcap", from, messages);
    Replay(base_ + "/" + name + ".mcap", {"--topics", topics});
  }
  // Replays the live actors' statuses (best effort: in a burst some can be dropped) until the
  // learner's own status says it heard both (the live run's two actors; the live learner's
  // statuses are in the capture too, and are left out)
  bool HearTheActors(const Capture& rollout, const std::string& tag) {
    std::vector<Recorded> statuses;
    for (const Recorded& r : rollout.messages) {
      if (r.topic == "clrvis/NodeStatus" &&
          Decode<msg::NodeStatus>(r.message.data).role() == "actor") {
        statuses.push_back(r);
      }
    }
    testing::StatusWatch watch(domain_, testing::UniquePartition());
    for (int k = 0; k < 10; ++k) {
      ReplayMessages("statuses-" + tag, rollout, statuses);
      if (watch.WaitForCounter("learner", "live_actors", 2, 3s)) return true;
    }
    return false;
  }
  // The first sample of `reader` within a minute that `ok` says is the one
  template <typename T>
  bool TakeThe(dds::Reader<T>* reader, const std::function<bool(const T&)>& ok, T* out) {
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (reader->TakeWithin(1s, out).ok() && ok(*out)) return true;
    }
    return false;
  }

  int domain_ = 0;
  std::string base_;
  std::unique_ptr<dds::Participant> participant_;
  // whether this build is of the flavour that recorded the captures (tests/data/captures/
  // build.txt): only such a build computes the recorded bytes (core/build_info.h)
  bool recording_build_ = false;
  std::string recorded_flavour_;
};

// The reason a comparison with the recorded run does not hold for this build
#define SKIP_UNLESS_THE_RECORDING_BUILD()                                          \
  if (!recording_build_)                                                           \
  GTEST_SKIP() << "the captures were recorded by a build of another flavour (\""   \
               << recorded_flavour_ << "\"; this one: \"" << ThisBuild().Flavour() \
               << "\"): their bytes are that build's (README, Repeatability); "    \
                  "tests/data/make_captures.sh records them with this one"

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

// An embedder fed round 0's request and frames, then round 1's request, frames and the reward
// model fitted after round 0, publishes exactly the two maps the live embedder published.
TEST_F(CaptureReplayTest, AnEmbedderFedTheFramesBuildsTheLiveMaps) {
  SKIP_UNLESS_THE_RECORDING_BUILD();
  const Capture round = Load("round.mcap");
  const auto live = round.Samples<msg::StateMap>();
  ASSERT_EQ(live.size(), 2u);
  ASSERT_EQ(live[1].second.reward_model_version(), 1u);  // round 1 joined the reward model
  auto maps = std::move(dds::Reader<msg::StateMap>::Create(participant_.get())).value();
  ChildProcess embedder = StartNode("embedder");
  const std::string topics = "clrvis/SampleRequest,clrvis/LabelFrame,clrvis/RewardModelWeights";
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
    if (recording_build_) EXPECT_EQ(w, first_rollout->second) << tag;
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
