// EmbedderNode: the embedder process. Takes SampleRequest (a round opens), LabelFrame (the
// round's frames) and RewardModelWeights (the newest reward model) from DDS, builds the map
// with MapBuilder when the round is complete or timed out, and publishes the StateMap. All work
// happens on the thread that calls Run(), in a WaitSet loop; Stop() may be called from any
// thread. Malformed, stale and repeated samples are counted and dropped.
#pragma once

#include <atomic>
#include <memory>

#include "core/dds/endpoint.h"
#include "core/dds/take_loop.h"
#include "core/nn/reward_net.h"
#include "core/node_report.h"
#include "embedder/embedder_config.h"
#include "embedder/round_collector.h"

namespace clrvis {

struct EmbedderNodeOptions {
  std::string env = "reacher";
  EmbedderConfig config;
  dds::ParticipantOptions dds;
  uint64_t seed = 0;
  // if set, each round's map is also written to MAP_DIR/round_NNN.csv (state_id, x, y and the
  // frame's oracle reward, for figures such as the t-SNE progression; never read back)
  std::string map_dir;
};

class EmbedderNode {
 public:
  static StatusOr<std::unique_ptr<EmbedderNode>> Create(const EmbedderNodeOptions& options);
  Status Run(const std::atomic<bool>* stop_flag);
  void Stop() { loop_.Stop(); }
  int maps_published() const { return maps_published_; }
  // role embedder; counters: maps, rounds that timed out, frames taken and dropped
  NodeReport Report() const;

 private:
  explicit EmbedderNode(const EmbedderNodeOptions& options);
  void OnRequest(const msg::SampleRequest& request);
  void OnFrame(const msg::LabelFrame& frame);
  void OnRewardModel(const msg::RewardModelWeights& weights);
  void MaybeBuild();
  Status BuildAndPublish();

  EmbedderNodeOptions options_;
  int obs_dim_ = 0;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Reader<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::RewardModelWeights>> reward_weights_;
  std::unique_ptr<dds::Writer<msg::StateMap>> maps_;
  dds::TakeLoop loop_;
  std::unique_ptr<RoundCollector> collector_;
  std::unique_ptr<MapBuilder> builder_;
  std::unique_ptr<RewardNet> reward_model_;
  uint64_t reward_version_ = 0;
  uint64_t dropped_weights_ = 0;
  int maps_published_ = 0;
  uint64_t timed_out_rounds_ = 0;  // maps built with fewer frames than the round wanted
};

}  // namespace clrvis
