// ClrvisLoop::Report: what the learner's NodeStatus says of the loop (learner/clrvis_loop.h) —
// its round, phase and health, what it waits for, its suspects and counters — apart from the
// loop's steps, which it only reads.
#include <cmath>
#include <cstdio>
#include <map>

#include "learner/clrvis_loop.h"

namespace clrvis {
namespace {

// the learner's status names at most this many suspects (the rest are counted)
constexpr size_t kNamedSuspects = 16;

}  // namespace

std::string ClrvisLoop::RolloutWaiting() const {
  // "update 43: 512 steps to come (slot 0 of actor-0, idle 3 s of its 10 s; slot 1 not dealt)"
  std::string slots;
  for (const PpoLearner::Missing& m : ppo_->MissingSteps()) {
    const std::string& holder = rollout_ledger_.HolderOf(m.slot);
    char one[160];
    if (holder.empty()) {
      std::snprintf(one, sizeof(one), "slot %u not dealt", m.slot);
    } else {
      std::snprintf(one, sizeof(one), "slot %u of %s%s, idle %.0f s of its %.0f s", m.slot,
                    holder.c_str(), roster_.IsLive(holder, Now()) ? "" : " (not live)",
                    rollout_ledger_.IdleOf(holder, Now()), rollout_ledger_.DeadlineOf(holder));
    }
    slots += (slots.empty() ? "" : "; ") + std::string(one);
  }
  return "update " + std::to_string(ppo_->update() + 1) + ": " + std::to_string(ppo_->needed()) +
         " steps to come (" + slots + ")";
}

NodeReport ClrvisLoop::Report() const {
  const size_t live = roster_.Live(Now()).size();
  char detail[256];
  std::snprintf(detail, sizeof(detail), "phase=%s rounds=%d oracle_return=%.4g human_s=%.1f",
                LoopPhaseName(position_.phase), options_.learner.rounds, MeanRecentReturn(),
                dataset_->human_seconds());
  NodeReport r;
  r.role = "learner";
  r.node_id = "learner";
  r.round = static_cast<uint32_t>(round());
  r.health = done() ? Health::kStopping : Health::kOk;
  r.detail = detail;
  if (position_.phase == LoopPhase::kFeedback) {
    std::string waiting = feedback_->asked() ? feedback_->Waiting(Now()) : "";
    if (!feedback_->asked()) {
      waiting = "round " + std::to_string(round()) + ": waiting for " +
                (actors_arrived_ ? std::string("a live actor")
                                 : "the run's " + std::to_string(options_.actors) + " actors (" +
                                       std::to_string(live) + " live)");
    }
    r.detail = waiting + "; " + r.detail;
  }
  if (position_.phase == LoopPhase::kTraining && !ppo_->ready())
    r.detail = RolloutWaiting() + "; " + r.detail;
  const std::map<std::string, double>& suspects = roster_.suspects();
  if (!done() && !suspects.empty()) {
    // an actor that sits on its work: the run goes on without it, slower
    r.health = Health::kDegraded;
    std::string names;
    for (const auto& [id, since] : suspects) names += (names.empty() ? "" : ", ") + id;
    r.detail += " suspect actors (held work past their deadline, dealt to others): " + names;
  }
  const LearnerCounters& c = counters_;
  r.Add("env_steps", static_cast<uint64_t>(ppo_->global_step()));
  r.Add("total_steps", static_cast<uint64_t>(options_.learner.total_steps()));
  r.Add("updates", static_cast<uint64_t>(ppo_->update()));
  r.Add("live_actors", live);
  // how long this session took to meet its actors (discovery, security handshakes): 0 before
  if (actors_met_s_ >= 0)
    r.Add("actors_met_ms", static_cast<uint64_t>(std::llround(actors_met_s_ * 1000)));
  r.Add("chunks", c.chunks);
  r.Add("stale_chunks", c.stale_chunks);
  r.Add("malformed_chunks", c.malformed_chunks);
  r.Add("frames", c.frames);
  r.Add("stale_frames", c.stale_frames);
  r.Add("malformed_frames", c.malformed_frames);
  r.Add("undealt_work", c.undealt_work);
  r.Add("impersonations", c.impersonations);
  r.Add("stale_feedback", c.stale_feedback);
  r.Add("malformed_feedback", c.malformed_feedback);
  r.Add("republished", c.republished);
  r.Add("human_ms", static_cast<uint64_t>(std::llround(dataset_->human_seconds() * 1000)));
  r.Add("rankings", dataset_->rankings().size());
  r.Add("comparison_sets", dataset_->comparison_sets().size());
  r.Add("sample_requests", c.sample_requests);
  r.Add("asked_actors", c.asked_actors);
  r.Add("lost_actors", c.lost_actors);
  r.Add("overdue_actors", c.overdue_actors);
  r.Add("suspect_actors", suspects.size());
  // each suspect by name (an actor reads its own: actors/actor_node.h), the first few
  size_t named = 0;
  for (const auto& [id, since] : suspects) {
    if (++named > kNamedSuspects) break;
    r.Add(std::string(kSuspectCounterPrefix) + id,
          static_cast<uint64_t>(std::max(0.0, Now() - since)));
  }
  r.Add("reasked_states", c.reasked_states);
  r.Add("reasked_rounds", c.reasked_rounds);
  r.Add("reward_fits", c.reward_fits);
  r.Add("session", session_.number);
  r.Add("resumed", resumed() ? 1 : 0);
  r.Add("resumed_round", resumed() ? static_cast<uint64_t>(resumed_round_) : 0);
  r.Add("finished", done() ? 1 : 0);
  return r;
}

}  // namespace clrvis
