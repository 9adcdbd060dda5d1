// FrameGate: the embedder and the labeler take an actor's frames as the learner does: only of a
// sample slot the learner dealt to that actor (a request's `work`, whose copies for actors on
// probation count too; every request of the round counts: a slot dealt again went to another
// actor, and the first actor's copy is the same bytes), and only under the certificate the
// learner holds that actor id bound to (each SampleWork names it: core/actor_identities.h binds
// an id to the identity whose status first announced it, at the learner). So one host's key can
// send neither another actor's frames nor frames of a slot no one asked it for: the first (or
// last) copy of a state the person sees. A frame of a slot dealt to its actor under another
// identity is refused and counted. The learner's is the one binding: these nodes read no actor
// status (a status that never reached one of them, or an attacker's that reached it first,
// would hold or misjudge a round's frames; measured: a run whose embedder never matched its
// actor's NodeStatus waited for ever, tests/secure_run_test.cc).
//
// A frame that comes before the request that dealt its slot (other writers: DDS gives no order
// between them) is held until it came: one per actor, identity and state (a repeated one
// replaces nothing), at most kMaxHeld per identity, so that a key sending frames no one asked
// for fills only its own share; a frame beyond that is refused. A request of round r drops (and
// counts refused) what is held of rounds before r - 1 and forgets their deals: those rounds are
// over for both nodes. Without DDS Security (identity "") every frame passes at once: nothing
// tells a run's nodes from attackers then (core/dds/run_identity.h). (Measured: with this check
// off, another actor host's key sending well-formed frames of round states as "actor-1" changed
// a secure run's bytes, tests/secure_run_test.cc.)
//
// Plain values; not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/sampling.h"

namespace clrvis {

template <typename Frame>
class FrameGate {
 public:
  static constexpr size_t kMaxHeld = 4096;  // per identity
  // a deal's actor id and identity are from outside: longer ones are not kept (as the
  // learner's roster and a chunk's check, core/rollout_chunk.cc)
  static constexpr size_t kMaxName = 128;

  // A request of round `round` whose work deals (or gives a copy of) each slot to its actor
  // under its identity: the frames held that are now to be taken, in key order (actor,
  // identity, state); those of an actor's slot dealt under another identity are refused.
  std::vector<Frame> Deal(uint32_t round, const std::vector<SampleWork>& work) {
    if (round < floor_) return {};  // a request of a round already forgotten
    if (round >= 1 && round - 1 > floor_) Forget(round - 1);
    Deals& dealt = deals_[round];
    for (const SampleWork& w : work) {
      if (w.actor_id.size() > kMaxName || w.identity.size() > kMaxName) continue;
      dealt[{w.slot, w.actor_id}].insert(w.identity);
    }
    std::vector<Frame> released;
    for (auto it = held_.begin(); it != held_.end();) {
      const auto& [actor_id, identity, state_id] = it->first;
      const Verdict v = Judge(state_id, actor_id, identity);
      if (v == Verdict::kNotDealt) {
        ++it;
        continue;
      }
      if (v == Verdict::kTake) {
        released.push_back(std::move(it->second));
      } else {
        ++impersonations_;
      }
      it = Drop(it);
    }
    return released;
  }

  // A frame of state `state_id` of actor `actor_id` from `identity`: the frame, if it is to be
  // taken now; nothing if it is held or refused.
  std::optional<Frame> Offer(uint64_t state_id, const std::string& actor_id,
                             const std::string& identity, Frame frame) {
    if (identity.empty()) return frame;
    switch (Judge(state_id, actor_id, identity)) {
      case Verdict::kTake:
        return frame;
      case Verdict::kAnotherIdentity:
        ++impersonations_;
        return std::nullopt;
      case Verdict::kNotDealt:
        break;
    }
    if (PlaceOf(state_id).round < floor_) {
      ++foreign_;  // of a round that is over
      return std::nullopt;
    }
    const Key key = std::make_tuple(actor_id, identity, state_id);
    if (held_.count(key) == 0) {
      size_t& of_identity = held_of_[identity];
      if (of_identity >= kMaxHeld) {
        ++foreign_;
        return std::nullopt;
      }
      ++of_identity;
      held_.emplace(key, std::move(frame));
    }
    return std::nullopt;
  }

  // frames of an actor's slot dealt to it under another identity
  uint64_t impersonations() const { return impersonations_; }
  // frames never dealt to their actor (of a round that is over when refused) or beyond kMaxHeld
  uint64_t foreign() const { return foreign_; }
  uint64_t refused() const { return impersonations() + foreign(); }
  size_t held() const { return held_.size(); }

 private:
  using Key = std::tuple<std::string, std::string, uint64_t>;  // actor, identity, state
  // (slot, actor) -> the identities it was dealt under, of one round
  using Deals = std::map<std::pair<uint32_t, std::string>, std::set<std::string>>;
  enum class Verdict { kTake, kAnotherIdentity, kNotDealt };

  Verdict Judge(uint64_t state_id, const std::string& actor_id, const std::string& identity) const {
    const StatePlace place = PlaceOf(state_id);
    const auto round = deals_.find(static_cast<uint32_t>(place.round));
    if (round == deals_.end()) return Verdict::kNotDealt;
    const auto dealt = round->second.find({place.slot, actor_id});
    if (dealt == round->second.end()) return Verdict::kNotDealt;
    return dealt->second.count(identity) != 0 ? Verdict::kTake : Verdict::kAnotherIdentity;
  }

  // Forgets the rounds before `floor`: their deals, and their held frames (refused).
  void Forget(uint32_t floor) {
    floor_ = floor;
    deals_.erase(deals_.begin(), deals_.lower_bound(floor));
    for (auto it = held_.begin(); it != held_.end();) {
      if (PlaceOf(std::get<2>(it->first)).round >= floor) {
        ++it;
      } else {
        ++foreign_;
        it = Drop(it);
      }
    }
  }

  // A held frame out of the store and its identity's count; the next one.
  typename std::map<Key, Frame>::iterator Drop(typename std::map<Key, Frame>::iterator it) {
    --held_of_[std::get<1>(it->first)];
    return held_.erase(it);
  }

  std::map<uint32_t, Deals> deals_;  // round -> its deals
  uint32_t floor_ = 0;               // rounds before it are forgotten
  std::map<Key, Frame> held_;
  std::map<std::string, size_t> held_of_;  // identity -> frames held
  uint64_t impersonations_ = 0, foreign_ = 0;
};

}  // namespace clrvis
