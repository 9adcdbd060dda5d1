// EmbedderNode: the embedder process. Takes SampleRequest (a round opens), LabelFrame (the
// round's frames) and RewardModelWeights (the newest reward model) from DDS, builds the map
// with MapBuilder once the round has all its frames (in state-id order) and the reward model
// its request names, and publishes the StateMap. With a checkpoint file
// (embedder/embedder_checkpoint.h) it saves the encoder and the map before publishing, and a
// restarted embedder goes on from there. All work happens on the thread that calls Run(), in a
// WaitSet loop; Stop() may be called from any thread. Malformed, stale and repeated samples are
// counted and dropped; a map that cannot be what a repeated run would build (a round that
// timed out, another reward model than the one asked for) is counted as unrepeatable.
// Its NodeStatus (core/dds/status_beacon.h, also while a map is being built) says what it is
// doing (collecting a round's frames, training the encoder at step s of S, t-SNE, waiting for
// the reward model the round asks for) and turns DEGRADED, with the reason, while its last map
// was not what a repeated run would build or the reward model it waits for is 10 s late.
#pragma once

#include <atomic>
#include <memory>

#include "core/clock.h"
#include "core/dds/endpoint.h"
#include "core/dds/gated_frames.h"
#include "core/dds/peer_watch.h"
#include "core/dds/status_beacon.h"
#include "core/dds/take_loop.h"
#include "core/nn/reward_net.h"
#include "core/node_report.h"
#include "core/thread_pool.h"
#include "embedder/embedder_checkpoint.h"
#include "embedder/embedder_config.h"
#include "embedder/round_collector.h"

namespace clrvis {

struct EmbedderNodeOptions {
  std::string env = "reacher";
  EmbedderConfig config;
  dds::ParticipantOptions dds;
  uint64_t seed = 0;
  // if set, each round's map is also written to MAP_DIR/round_NNN.csv (state_id, x, y, the
  // frame's oracle reward and the learned reward of the model the map joined (nan before the
  // first), for figures such as the t-SNE progression and the dashboard; never read back)
  std::string map_dir;
  std::string checkpoint;  // if set: saved after every map, and gone on from at the start
  // false: each round's "map" is its states alone, in state-id order, without positions (no
  // encoder, no t-SNE): what a labeler that places nothing on a map (DRLHP) needs
  bool positions = true;
};

class EmbedderNode {
 public:
  static StatusOr<std::unique_ptr<EmbedderNode>> Create(const EmbedderNodeOptions& options);
  Status Run(const std::atomic<bool>* stop_flag);
  void Stop() { loop_.Stop(); }
  int maps_published() const { return maps_published_; }
  // role embedder; counters: maps, rounds that timed out, unrepeatable maps, frames taken and
  // dropped
  NodeReport Report() const;

 private:
  explicit EmbedderNode(const EmbedderNodeOptions& options);
  void OnRequest(const msg::SampleRequest& request);
  void OnFrame(const msg::LabelFrame& frame);
  void OnRewardModel(const msg::RewardModelWeights& weights);
  void MaybeBuild();
  Status BuildAndPublish();
  Status PublishStates(uint32_t round, const std::vector<RoundFrame>& frames);
  Status Publish(const PublishedMap& map);
  Status WriteMapCsv(const std::vector<RoundFrame>& frames, const PublishedMap& map,
                     const nn::VecX<float>& learned) const;
  void AddLiveProgress(NodeReport* report) const;  // on the beacon's thread: atomics only

  EmbedderNodeOptions options_;
  int obs_dim_ = 0;
  SteadyClock clock_;
  std::unique_ptr<dds::Participant> participant_;
  // the learner, labeler and actors met in time; it may stall the node only while it has
  // taken no frame and made no map (a new participant would miss the frames it had)
  std::unique_ptr<dds::PeerWatch> peers_;
  std::unique_ptr<dds::Reader<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Reader<msg::LabelFrame>> frames_;
  FrameGate<msg::LabelFrame> gate_;
  std::unique_ptr<dds::Reader<msg::RewardModelWeights>> reward_weights_;
  std::unique_ptr<dds::Writer<msg::StateMap>> maps_;
  dds::TakeLoop loop_;
  std::unique_ptr<RoundCollector> collector_;
  std::unique_ptr<ThreadPool> pool_;  // the encoder's; asleep outside a map's training
  MapProgress progress_;              // the builder's, read by the beacon
  std::unique_ptr<MapBuilder> builder_;
  std::unique_ptr<RewardNet> reward_model_;
  uint64_t reward_version_ = 0;
  uint64_t wanted_reward_version_ = 0;    // the open round's request names it
  std::optional<PublishedMap> last_map_;  // the last one built (or restored)
  uint64_t dropped_weights_ = 0;
  int maps_published_ = 0;
  uint64_t timed_out_rounds_ = 0;  // maps built with fewer frames than the round wanted
  uint64_t unrepeatable_maps_ = 0;
  std::string degraded_;  // why the last map is not what a repeated run would build
  Status failure_;        // a map that could not be built, made durable or sent: the node stops
  RoundCollector::Clock::time_point complete_since_;  // the round's frames all came (then)
  std::unique_ptr<dds::StatusBeacon> beacon_;         // last: stopped before what it reads goes
};

}  // namespace clrvis
