#include "embedder/embedder_loop.h"

#include <cstdio>
#include <sstream>

#include "core/files.h"
#include "core/task_spec.h"

namespace clrvis {

StatusOr<std::unique_ptr<EmbedderLoop>> EmbedderLoop::Create(const EmbedderLoopOptions& o,
                                                             const Clock* clock) {
  CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* spec, FindTask(o.env));
  if (!o.map_dir.empty()) CLRVIS_RETURN_IF_ERROR(MakeDirectories(o.map_dir));
  std::unique_ptr<EmbedderLoop> loop(new EmbedderLoop(o, clock));
  loop->obs_dim_ = spec->obs_dim;
  loop->collector_ = std::make_unique<RoundCollector>(
      100, spec->obs_dim,
      std::chrono::milliseconds(static_cast<int64_t>(o.config.round_timeout_s * 1000)),
      static_cast<size_t>(o.config.min_frames));
  loop->pool_ = std::make_unique<ThreadPool>(o.config.threads);
  loop->builder_ = std::make_unique<MapBuilder>(100, o.config.map, o.seed, loop->pool_.get());
  loop->builder_->set_progress(&loop->progress_);
  if (!o.checkpoint.empty()) {
    CLRVIS_ASSIGN_OR_RETURN(loop->last_map_,
                            LoadEmbedderCheckpoint(o.checkpoint, loop->builder_.get()));
    if (loop->last_map_) {
      // that round is done: its frames are stale from now on
      loop->collector_->Open(loop->last_map_->round, 0, 1, loop->Now());
      (void)loop->collector_->Take();
      std::printf("embedder: going on from %s after round %u's map\n", o.checkpoint.c_str(),
                  loop->last_map_->round);
      std::fflush(stdout);
    }
  }
  return loop;
}

RoundCollector::Clock::time_point EmbedderLoop::Now() const {
  return RoundCollector::Clock::time_point(
      std::chrono::duration_cast<RoundCollector::Clock::duration>(
          std::chrono::duration<double>(clock_->Seconds())));
}

void EmbedderLoop::OnRequest(const SampleRequest& request, EmbedderOutputs* outputs) {
  if (last_map_ && request.round == last_map_->round) {
    // a round this embedder (or the one before it, by the checkpoint) has mapped, asked again
    // (a resumed learner): the same map again, once per request
    if (Status s = Send(*last_map_, outputs); !s.ok()) {
      std::fprintf(stderr, "embedder: round %u: %s\n", request.round, s.ToString().c_str());
    }
    return;
  }
  // another request of an open round (an actor was lost: its slots to others) changes nothing
  auto is_open = [&] { return collector_->open() && collector_->round() == request.round; };
  const bool was_open = is_open();
  collector_->Open(request.round, request.states_wanted, request.slots, Now());
  if (!was_open && is_open()) {
    wanted_reward_version_ = request.reward_model_version;
    complete_since_ = Now();  // not before it opened, if its frames all come before a tick
    std::printf("embedder: round %u opened, %u frames wanted, reward model v%llu\n", request.round,
                request.states_wanted, static_cast<unsigned long long>(wanted_reward_version_));
    std::fflush(stdout);
  }
}

void EmbedderLoop::OnFrame(const LabelFrame& frame) {
  (void)collector_->Add(frame.round, frame.state_id, frame.state, frame.image_png,
                        frame.oracle_reward);
}

void EmbedderLoop::OnRewardModel(uint64_t version, const StatusOr<RewardNetWeights>& weights) {
  if (reward_model_ && version <= reward_version_) {
    ++dropped_weights_;  // stale or repeated
    return;
  }
  if (!weights.ok() || weights->spec.input != obs_dim_) {
    ++dropped_weights_;
    return;
  }
  auto model = RewardNet::FromWeights(*weights);
  if (!model.ok()) {
    ++dropped_weights_;
    return;
  }
  reward_model_ = std::move(*model);
  reward_version_ = version;
}

bool EmbedderLoop::fresh() const {
  return collector_->counters().accepted == 0 && !last_map_ && maps_published_ == 0;
}

Status EmbedderLoop::Tick(EmbedderOutputs* outputs) {
  if (!failure_.ok()) return failure_;
  const auto now = Now();
  if (!collector_->Complete()) complete_since_ = now;
  const bool complete = collector_->Complete() && reward_version_ >= wanted_reward_version_;
  if (!complete && !collector_->TimedOut(now)) return Status::Ok();
  NodeReport building = Report();
  building.detail = "round " + std::to_string(collector_->round()) + ": building the map of " +
                    std::to_string(collector_->have()) + " frames";
  outputs->Building(building);
  if (Status s = BuildAndSend(outputs); !s.ok()) {
    // the learner waits for this round's map: a map not written, checkpointed or sent would
    // stall the run for ever, so the node stops with the reason (the run says it; --resume
    // continues from the checkpoint)
    failure_ =
        Status(s.code(), "round " + std::to_string(collector_->round()) + "'s map: " + s.message());
    std::fprintf(stderr, "embedder: %s; stopping\n", failure_.ToString().c_str());
  }
  return failure_;
}

Status EmbedderLoop::BuildAndSend(EmbedderOutputs* outputs) {
  const uint32_t round = collector_->round();
  const uint32_t wanted = collector_->wanted();
  std::vector<RoundFrame> frames = collector_->Take();
  bool repeatable = true;
  if (frames.size() < wanted) {
    ++timed_out_rounds_;
    repeatable = false;
    std::printf("embedder: round %u timed out with %zu of %u frames; %zu missing\n", round,
                frames.size(), wanted, wanted - frames.size());
  }
  // the reward model the round's request names (none before the first)
  const bool join_reward = reward_model_ && wanted_reward_version_ > 0;
  if (reward_version_ != wanted_reward_version_) {
    repeatable = false;
    std::printf("embedder: round %u joins reward model v%llu, not v%llu as asked\n", round,
                static_cast<unsigned long long>(reward_version_),
                static_cast<unsigned long long>(wanted_reward_version_));
  }
  degraded_.clear();
  if (!repeatable) {
    ++unrepeatable_maps_;
    degraded_ =
        "round " + std::to_string(round) + "'s map is not what a repeated run would build (" +
        (frames.size() < wanted
             ? std::to_string(frames.size()) + " of " + std::to_string(wanted) + " frames came"
             : "reward model v" + std::to_string(reward_version_) + ", not v" +
                   std::to_string(wanted_reward_version_)) +
        ")";
    std::printf("embedder: round %u's map is not what a repeated run would build\n", round);
  }
  if (!options_.positions) return SendStates(round, frames, outputs);
  std::vector<Image> images;
  Eigen::MatrixXd states(obs_dim_, static_cast<Eigen::Index>(frames.size()));
  for (size_t i = 0; i < frames.size(); ++i) {
    images.push_back(std::move(frames[i].image));
    for (int d = 0; d < obs_dim_; ++d) states(d, static_cast<Eigen::Index>(i)) = frames[i].state[d];
  }
  Eigen::MatrixXd reward_block;
  nn::VecX<float> learned;  // each state's learned reward, for the figures and the dashboard
  if (join_reward) {
    nn::MatX<float> embedding;
    reward_model_->Embed(states.cast<float>(), &embedding);
    reward_block = embedding.cast<double>();
    reward_model_->Predict(states.cast<float>(), &learned);
  }
  CLRVIS_ASSIGN_OR_RETURN(MapResult map,
                          builder_->Build(round, images, join_reward ? &reward_block : nullptr));
  StateMap out;
  out.round = round;
  out.reward_model_version = join_reward ? reward_version_ : 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    out.state_ids.push_back(frames[i].state_id);
    out.xy.push_back(static_cast<float>(map.xy(static_cast<Eigen::Index>(i), 0)));
    out.xy.push_back(static_cast<float>(map.xy(static_cast<Eigen::Index>(i), 1)));
  }
  // the figures' copy, then the checkpoint, then the map: a map that went out is in the
  // checkpoint
  CLRVIS_RETURN_IF_ERROR(WriteMapCsv(frames, out, learned));
  CLRVIS_RETURN_IF_ERROR(CheckpointAndSend(out, outputs));
  const RoundCounters& c = collector_->counters();
  std::printf(
      "embedder: round %u map of %zu states published (train %.2f s, embed %.2f s, "
      "t-SNE %.2f s, KL %.3f; reward model v%llu; frames dropped: %llu stale, %llu "
      "repeated, %llu malformed)\n",
      round, frames.size(), map.seconds.train, map.seconds.embed, map.seconds.tsne,
      map.kl_divergence, static_cast<unsigned long long>(out.reward_model_version),
      static_cast<unsigned long long>(c.stale), static_cast<unsigned long long>(c.duplicate),
      static_cast<unsigned long long>(c.malformed));
  std::fflush(stdout);
  return Status::Ok();
}

Status EmbedderLoop::SendStates(uint32_t round, const std::vector<RoundFrame>& frames,
                                EmbedderOutputs* outputs) {
  StateMap out;
  out.round = round;
  // the reward model the round's request names: a DRLHP labeler that selects its queries by the
  // ensemble's disagreement asks with that one
  out.reward_model_version = wanted_reward_version_;
  for (const RoundFrame& f : frames) out.state_ids.push_back(f.state_id);
  CLRVIS_RETURN_IF_ERROR(CheckpointAndSend(out, outputs));
  std::printf(
      "embedder: round %u: its %zu states published (no positions: the labeler needs "
      "none)\n",
      round, frames.size());
  std::fflush(stdout);
  return Status::Ok();
}

Status EmbedderLoop::CheckpointAndSend(const StateMap& map, EmbedderOutputs* outputs) {
  if (!options_.checkpoint.empty()) {
    CLRVIS_RETURN_IF_ERROR(SaveEmbedderCheckpoint(options_.checkpoint, *builder_, map));
  }
  last_map_ = map;
  return Send(map, outputs);
}

Status EmbedderLoop::Send(const StateMap& map, EmbedderOutputs* outputs) {
  CLRVIS_RETURN_IF_ERROR(outputs->SendMap(map));
  ++maps_published_;
  return Status::Ok();
}

Status EmbedderLoop::WriteMapCsv(const std::vector<RoundFrame>& frames, const StateMap& map,
                                 const nn::VecX<float>& learned) const {
  if (options_.map_dir.empty()) return Status::Ok();
  char name[32];
  std::snprintf(name, sizeof(name), "/round_%03u.csv", map.round);
  std::ostringstream csv;
  csv << "state_id,x,y,oracle_reward,learned_reward\n";
  for (size_t i = 0; i < frames.size(); ++i) {
    csv << frames[i].state_id << "," << map.xy[2 * i] << "," << map.xy[2 * i + 1] << ","
        << frames[i].oracle_reward << ",";
    if (static_cast<Eigen::Index>(i) < learned.size()) {
      csv << learned[static_cast<Eigen::Index>(i)];
    } else {
      csv << "nan";  // before the first reward model
    }
    csv << "\n";
  }
  return ReplaceFile(options_.map_dir + name, csv.str());
}

NodeReport EmbedderLoop::Report() const {
  NodeReport r;
  r.role = "embedder";
  r.node_id = "embedder";
  r.round = collector_->round();
  r.health = Health::kOk;
  const std::string round = "round " + std::to_string(collector_->round());
  const bool waiting_for_model = collector_->Complete() && reward_version_ < wanted_reward_version_;
  if (collector_->open() && waiting_for_model) {
    r.detail = round + ": its frames came; waiting for reward model v" +
               std::to_string(wanted_reward_version_) + " (have v" +
               std::to_string(reward_version_) + ")";
    if (Now() - complete_since_ > std::chrono::seconds(10)) r.health = Health::kDegraded;
  } else if (collector_->open()) {
    r.detail = round + ": collecting frames, " + std::to_string(collector_->have()) + " of " +
               std::to_string(collector_->wanted());
  } else if (maps_published_ > 0 || last_map_) {
    r.detail = round + "'s map published; waiting for the next round";
  } else {
    r.detail = "waiting for the first round";
  }
  if (!failure_.ok()) {
    r.health = Health::kDegraded;
    r.detail = "stopping: " + failure_.message() + "; " + r.detail;
  } else if (!degraded_.empty()) {
    r.health = Health::kDegraded;
    r.detail = degraded_ + "; " + r.detail;
  }
  const RoundCounters& c = collector_->counters();
  r.Add("maps", static_cast<uint64_t>(maps_published_));
  r.Add("timed_out_rounds", timed_out_rounds_);
  r.Add("unrepeatable_maps", unrepeatable_maps_);
  r.Add("frames", c.accepted);
  r.Add("round_frames", collector_->open() ? collector_->have() : 0);
  r.Add("round_frames_wanted", collector_->open() ? collector_->wanted() : 0);
  r.Add("stale_frames", c.stale);
  r.Add("repeated_frames", c.duplicate);
  r.Add("malformed_frames", c.malformed);
  r.Add("dropped_reward_models", dropped_weights_);
  r.Add("reward_model_version", reward_version_);
  r.Add("train_step", static_cast<uint64_t>(progress_.train_step.load()));
  r.Add("train_steps", static_cast<uint64_t>(options_.config.map.encoder.StepsOf(r.round)));
  return r;
}

void EmbedderLoop::AddLiveProgress(NodeReport* r) const {
  const int phase = progress_.phase.load(std::memory_order_relaxed);
  const int step = progress_.train_step.load(std::memory_order_relaxed);
  for (auto& [name, value] : r->counters) {
    if (name == "train_step") value = static_cast<uint64_t>(step);
  }
  if (phase == MapProgress::kIdle) return;
  r->detail = "round " + std::to_string(r->round) + ": " + MapPhaseName(phase);
  if (phase == MapProgress::kTraining) {
    r->detail += ", step " + std::to_string(step) + " of " +
                 std::to_string(options_.config.map.encoder.StepsOf(r->round));
  }
}

}  // namespace clrvis
