// ClrvisLoop's inputs (learner/clrvis_loop.h): every sample from outside is judged before it
// moves anything — its writer's certificate speaks for the actor id it names
// (core/actor_identities.h), it is well formed, of a policy version or round the loop is at, and
// of work the loop dealt to that actor — and each refusal is counted by its reason.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "learner/clrvis_loop.h"

namespace clrvis {
namespace {

// frame readers (embedders, labelers) whose restarts the loop keeps: ids come from the network
constexpr size_t kMaxFrameReaders = 64;

}  // namespace

void ClrvisLoop::OnChunk(const RolloutChunk& c, const std::string& identity) {
  if (done()) return;
  if (!identities_.Speaks(c.actor_id, identity)) {
    ++counters_.impersonations;
    return;
  }
  const auto malformed = [this](const Status& why) {
    if (++counters_.malformed_chunks <= 5) {
      std::fprintf(stderr, "learner: dropped a chunk: %s\n", why.ToString().c_str());
    }
  };
  // malformed in itself first: what a sample says of itself does not depend on when it came
  if (Status s = c.Validate(ppo_->obs_dim(), ppo_->act_dim()); !s.ok()) return malformed(s);
  if (c.policy_version < accept_from_version_) {
    ++counters_.stale_chunks;  // made by parameters PPO has moved on from
    return;
  }
  if (c.policy_version > last_version_) {
    ++counters_.malformed_chunks;  // weights this learner never published
    return;
  }
  if (!rollout_ledger_.WasOffered(c.slot, c.actor_id)) {
    ++counters_.undealt_work;  // the first copy of a slot is not for any actor to send
    return;
  }
  auto took = ppo_->AddChunk(c);
  if (!took.ok()) return malformed(took.status());
  ++counters_.chunks;
  roster_.Delivered(c.actor_id);
  if (*took > 0) {
    rollout_ledger_.Moved(c.slot, Now());
    if (ppo_->SlotFilled(c.slot)) rollout_ledger_.Finished(c.slot);
  }
}

void ClrvisLoop::OnFrame(const LabelFrame& f, const std::string& identity) {
  if (!identities_.Speaks(f.actor_id, identity)) {
    ++counters_.impersonations;
    return;
  }
  // the state vector is what is learnt from; the frame's oracle reward is for the simulated
  // labelers and, here, only for the reward model's agreement in metrics.csv
  if (f.state.size() != static_cast<size_t>(ppo_->obs_dim()) ||
      !std::all_of(f.state.begin(), f.state.end(), [](float x) { return std::isfinite(x); })) {
    ++counters_.malformed_frames;  // whenever it came
    return;
  }
  if (position_.phase != LoopPhase::kFeedback || f.round != static_cast<uint32_t>(round())) {
    ++counters_.stale_frames;
    return;
  }
  if (!feedback_->OfferedTo(f)) {
    ++counters_.undealt_work;
    return;
  }
  if (!feedback_->AddFrame(f, Now())) {
    ++counters_.malformed_frames;  // not a state of the round
    return;
  }
  ++counters_.frames;
  roster_.Delivered(f.actor_id);
}

bool ClrvisLoop::TakesFeedback(const Status& valid, uint32_t feedback_round, const char* what) {
  if (!valid.ok()) {
    ++counters_.malformed_feedback;
    std::fprintf(stderr, "learner: dropped %s: %s\n", what, valid.ToString().c_str());
    return false;
  }
  if (position_.phase != LoopPhase::kFeedback || feedback_round != static_cast<uint32_t>(round())) {
    ++counters_.stale_feedback;
    return false;
  }
  return true;
}

void ClrvisLoop::OnRanking(const ClusterRanking& r) {
  if (TakesFeedback(r.Validate(), r.round, "a ranking")) feedback_->SetRanking(r);
}

void ClrvisLoop::OnComparisons(const ComparisonSet& c) {
  if (TakesFeedback(c.Validate(), c.round, "comparisons")) feedback_->SetComparisons(c);
}

void ClrvisLoop::OnActorStatus(const std::string& actor_id, const std::string& identity) {
  if (!identities_.Claim(actor_id, identity)) {
    ++counters_.impersonations;
    return;
  }
  roster_.Heard(actor_id, Now());
}

void ClrvisLoop::OnNodeStatus(const NodeReport& report) {
  if (report.role != "embedder" && report.role != "labeler") return;
  const uint64_t restarts = report.Counter("discovery_restarts").value_or(0);
  const bool heard_before = reader_restarts_.count(report.node_id) != 0;
  if (!heard_before && reader_restarts_.size() >= kMaxFrameReaders) return;  // ids from outside
  uint64_t& known = reader_restarts_[report.node_id];  // 0 before it was heard
  // (a restart outside a round's wait for feedback missed no frame of it)
  if (restarts > known && position_.phase == LoopPhase::kFeedback && feedback_->asked()) {
    reader_restarted_ = report.node_id;
  }
  known = std::max(known, restarts);
}

}  // namespace clrvis
