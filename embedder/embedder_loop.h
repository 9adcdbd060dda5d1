// EmbedderLoop: the embedder's logic without DDS — requests, frames and reward models in as
// plain values, the round's map out through EmbedderOutputs, time from an injected clock.
// embedder/embedder_node.h wires it to DDS. One thread at a time (the map builder's progress is
// read by another: AddLiveProgress).
//
// - A request opens its round (RoundCollector: the round's frames, in state-id order); another
//   request of an open round changes nothing; one of the round it mapped last (a resumed
//   learner's) gets the same map again, once per request.
// - A reward model newer than the one it holds, of the env's input size, replaces it; others
//   are counted (dropped_reward_models).
// - Tick: once the round has all its frames and the reward model its request names (or the
//   round timed out with at least embedder.min_frames), it builds the map (MapBuilder: the
//   contrastive encoder, the reward model's embedding, PCA, t-SNE), writes its CSV to map_dir,
//   the checkpoint, then sends it: a map that went out is in the checkpoint. Without positions
//   (a DRLHP labeler's run) the round's states alone, in state-id order. A map that cannot be
//   what a repeated run would build (a round that timed out, another reward model than the one
//   asked for) is counted (unrepeatable_maps) and the report says so. A map that cannot be
//   built, written, checkpointed or sent is the loop's failure: the learner waits for it, so the
//   node stops with the reason.
// - With a checkpoint it goes on from the last map saved: that round is done, its frames stale.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/clock.h"
#include "core/nn/reward_net.h"
#include "core/node_report.h"
#include "core/sampling.h"
#include "core/state_map.h"
#include "core/status.h"
#include "core/thread_pool.h"
#include "embedder/embedder_checkpoint.h"
#include "embedder/embedder_config.h"
#include "embedder/round_collector.h"

namespace clrvis {

struct EmbedderLoopOptions {
  std::string env = "reacher";
  EmbedderConfig config;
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

class EmbedderOutputs {
 public:
  virtual ~EmbedderOutputs() = default;
  virtual Status SendMap(const StateMap& map) = 0;
  // the report while a map is being built (minutes of it): for the node's status
  virtual void Building(const NodeReport& report) = 0;
};

class EmbedderLoop {
 public:
  static StatusOr<std::unique_ptr<EmbedderLoop>> Create(const EmbedderLoopOptions& options,
                                                        const Clock* clock);

  void OnRequest(const SampleRequest& request, EmbedderOutputs* outputs);
  void OnFrame(const LabelFrame& frame);
  void OnRewardModel(uint64_t version, const StatusOr<RewardNetWeights>& weights);
  // Builds and sends the round's map once it may; an error is the loop's failure (failure()).
  Status Tick(EmbedderOutputs* outputs);

  // Whether it has taken no frame and made no map: a new participant would lose nothing.
  bool fresh() const;
  // role embedder, its round, health and detail, and the counters (maps, timed-out rounds,
  // unrepeatable maps, frames taken and dropped, reward models dropped, the encoder's step)
  NodeReport Report() const;
  // on the status thread: the builder's phase and step (atomics only)
  void AddLiveProgress(NodeReport* report) const;
  int maps_published() const { return maps_published_; }
  const Status& failure() const { return failure_; }

 private:
  EmbedderLoop(const EmbedderLoopOptions& options, const Clock* clock)
      : options_(options), clock_(clock) {}
  RoundCollector::Clock::time_point Now() const;
  Status BuildAndSend(EmbedderOutputs* outputs);
  Status SendStates(uint32_t round, const std::vector<RoundFrame>& frames,
                    EmbedderOutputs* outputs);
  // the map made durable (the checkpoint: a map that went out is in it), kept, then sent
  Status CheckpointAndSend(const StateMap& map, EmbedderOutputs* outputs);
  Status Send(const StateMap& map, EmbedderOutputs* outputs);
  Status WriteMapCsv(const std::vector<RoundFrame>& frames, const StateMap& map,
                     const nn::VecX<float>& learned) const;

  EmbedderLoopOptions options_;
  const Clock* clock_;
  int obs_dim_ = 0;
  std::unique_ptr<RoundCollector> collector_;
  std::unique_ptr<ThreadPool> pool_;  // the encoder's; asleep outside a map's training
  MapProgress progress_;              // the builder's, read by the status thread
  std::unique_ptr<MapBuilder> builder_;
  std::unique_ptr<RewardNet> reward_model_;
  uint64_t reward_version_ = 0;
  uint64_t wanted_reward_version_ = 0;  // the open round's request names it
  std::optional<StateMap> last_map_;    // the last one built (or restored)
  uint64_t dropped_weights_ = 0;
  int maps_published_ = 0;
  uint64_t timed_out_rounds_ = 0;  // maps built with fewer frames than the round wanted
  uint64_t unrepeatable_maps_ = 0;
  std::string degraded_;  // why the last map is not what a repeated run would build
  Status failure_;        // a map that could not be built, made durable or sent
  RoundCollector::Clock::time_point complete_since_;  // the round's frames all came (then)
};

}  // namespace clrvis
