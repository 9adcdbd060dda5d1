#include "tests/support/hostile.h"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "core/image.h"
#include "tests/support/samples.h"

namespace clrvis::testing {

struct HostileStranger::Writers {
  std::unique_ptr<dds::Writer<msg::PolicyWeights>> policy;
  std::unique_ptr<dds::Writer<msg::RewardModelWeights>> reward;
  std::unique_ptr<dds::Writer<msg::SampleRequest>> request;
  std::unique_ptr<dds::Writer<msg::StateMap>> map;
  std::unique_ptr<dds::Writer<msg::NodeStatus>> status;
  std::unique_ptr<dds::Writer<msg::ClusterRanking>> ranking;
  std::unique_ptr<dds::Writer<msg::Comparisons>> comparisons;
  std::unique_ptr<dds::Writer<msg::LabelFrame>> frame;
};

namespace {
template <typename T>
std::unique_ptr<dds::Writer<T>> Make(dds::Participant* p) {
  auto w = dds::Writer<T>::Create(p);
  return w.ok() ? std::move(w).value() : nullptr;
}
template <typename T>
void Send(dds::Writer<T>* w, const T& sample, int* matched) {
  if (w == nullptr) return;
  *matched = std::max(*matched, w->Matched());
  (void)w->Write(sample);
}
}  // namespace

std::unique_ptr<HostileStranger> HostileStranger::Create(const dds::ParticipantOptions& options) {
  auto p = dds::Participant::Create(options);
  if (!p.ok()) return nullptr;
  std::unique_ptr<HostileStranger> s(new HostileStranger);
  s->participant_ = std::move(p).value();
  s->writers_ = std::make_unique<Writers>();
  Writers& w = *s->writers_;
  dds::Participant* raw = s->participant_.get();
  w.policy = Make<msg::PolicyWeights>(raw);
  w.reward = Make<msg::RewardModelWeights>(raw);
  w.request = Make<msg::SampleRequest>(raw);
  w.map = Make<msg::StateMap>(raw);
  w.status = Make<msg::NodeStatus>(raw);
  w.ranking = Make<msg::ClusterRanking>(raw);
  w.comparisons = Make<msg::Comparisons>(raw);
  w.frame = Make<msg::LabelFrame>(raw);
  // under DDS Security a stranger's permissions may refuse some of its writers: it publishes
  // with those it was let make
  s->writers_made_ = (w.policy != nullptr) + (w.reward != nullptr) + (w.request != nullptr) +
                     (w.map != nullptr) + (w.status != nullptr) + (w.ranking != nullptr) +
                     (w.comparisons != nullptr) + (w.frame != nullptr);
  return s;
}

HostileStranger::~HostileStranger() {
  writers_.reset();  // before the participant they belong to
}

void HostileStranger::Publish() {
  constexpr uint64_t kLast = std::numeric_limits<uint64_t>::max();
  Writers& w = *writers_;
  int& m = max_matched_;
  Send(w.policy.get(), SamplePolicyWeights(kLast, 1000), &m);
  Send(w.reward.get(), SampleRewardModelWeights(kLast), &m);
  msg::SampleRequest request = SampleSampleRequest(1000000);
  request.request(kLast);
  Send(w.request.get(), request, &m);
  Send(w.map.get(), SampleStateMap(1000000), &m);
  msg::NodeStatus stop = SampleNodeStatus(0);
  stop.role("learner");
  stop.node_id("learner");
  stop.health(msg::HEALTH_STOPPING);
  Send(w.status.get(), stop, &m);
  msg::NodeStatus actor = SampleNodeStatus(0);
  actor.role("actor");
  actor.node_id("actor-stranger");
  actor.health(msg::HEALTH_OK);
  Send(w.status.get(), actor, &m);
  for (uint32_t round = 0; round < 3; ++round) {
    Send(w.ranking.get(), SampleClusterRanking(round), &m);
    Send(w.comparisons.get(), SampleComparisons(round), &m);
    for (uint64_t j = 0; j < 4; ++j) {
      msg::LabelFrame f = SampleLabelFrame((uint64_t{round} << 40) + j);
      f.round(round);
      if (obs_dim_ > 0) {
        f.state(std::vector<float>(obs_dim_, 0.5f));
        f.width(static_cast<uint16_t>(image_size_));
        f.height(static_cast<uint16_t>(image_size_));
        f.image_png(png_);
        f.oracle_reward(1000.0);  // a state the simulated person would rank first
      }
      Send(w.frame.get(), f, &m);
    }
  }
  ++published_;
}

void HostileStranger::MakeFramesWellFormed(int obs_dim, int image_size) {
  Image image;
  image.width = image.height = image_size;
  image.rgb.assign(static_cast<size_t>(image_size) * image_size * 3, 200);
  auto png = EncodePng(image);
  if (!png.ok()) std::abort();
  png_ = std::move(png).value();
  obs_dim_ = obs_dim;
  image_size_ = image_size;
}

std::optional<int> PublishUntilExit(const std::vector<std::unique_ptr<HostileStranger>>& strangers,
                                    ChildProcess* run, std::chrono::seconds limit) {
  std::optional<int> exit;
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!exit && std::chrono::steady_clock::now() < deadline) {
    for (const auto& s : strangers) s->Publish();
    exit = run->Wait(std::chrono::milliseconds(100));
  }
  return exit;
}

}  // namespace clrvis::testing
