// What the committed-capture tests share (tests/capture_replay_test.cc,
// capture_run_replay_test.cc): the captures of tests/data/captures loaded in log-time order,
// written back as new captures, and a fixture that starts one real node with the recorded run's
// config on its own domain and partition and replays captures into it with `clrvis replay`.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <thread>

#include "core/build_info.h"
#include "core/dds/capture_topics.h"
#include "core/dds/endpoint.h"
#include "core/mcap/mcap.h"
#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

namespace clrvis {

using namespace std::chrono_literals;

inline const std::string kCaptures = std::string(CLRVIS_SOURCE_DIR) + "/tests/data/captures/";
inline const std::string kConfig = kCaptures + "reacher.yaml";

template <typename T>
T Decode(const std::string& bytes) {
  StatusOr<T> sample = dds::DecodeCaptured<T>(bytes);
  EXPECT_TRUE(sample.ok()) << sample.status().ToString();
  return sample.ok() ? std::move(sample).value() : T{};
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

inline Capture Load(const std::string& name) {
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
inline void Write(const std::string& path, const Capture& from,
                  const std::vector<Recorded>& messages) {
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

inline std::string Seconds(double s) {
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
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + base_).c_str());
  }

  // `clrvis NODE --config reacher.yaml` (or `config`) on this test's domain and partition
  ChildProcess StartNode(const std::string& node, std::vector<std::string> extra = {},
                         const std::string& config = kConfig) {
    std::vector<std::string> argv = {testing::BuiltProgram("deploy/clrvis"),
                                     node,
                                     "--config",
                                     config,
                                     "--domain",
                                     std::to_string(domain_),
                                     "--partition",
                                     testing::UniquePartition()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = testing::StartProcess(argv);
    EXPECT_TRUE(p.has_value());
    return std::move(*p);
  }
  // the recorded run's config with `line` added at the top of its `section:`, in this test's folder
  std::string ConfigWith(const std::string& section, const std::string& line) const {
    std::ifstream in(kConfig);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = text.find("\n" + section + ":\n");
    EXPECT_NE(at, std::string::npos) << section;
    text.insert(at + section.size() + 3, "  " + line + "\n");
    const std::string path = base_ + "/config.yaml";
    std::ofstream(path) << text;
    return path;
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
               << "\"): their bytes are that build's (docs/repeatability.md); "    \
                  "tests/data/make_captures.sh records them with this one"

}  // namespace clrvis
