// FrameGate: the embedder and the labeler take an actor's frames as the learner does: only
// under the certificate its actor id belongs to (core/actor_identities.h: each actor id is bound
// to the identity whose status first announced it), and only of a sample slot the learner dealt
// to that actor (a request's `work`, whose copies for actors on probation count too; every
// request of the round counts: a slot dealt again went to another actor, and the first actor's
// copy is the same bytes). So one host's key can send neither another actor's frames nor frames
// of a slot no one asked it for: the first (or last) copy of a state the person sees. A frame
// of another identity than its id's is refused and counted.
//
// A frame that comes before its actor's status or before the request that dealt its slot (other
// writers: DDS gives no order between them) is held until both came: one per actor, identity
// and state (a repeated one replaces nothing), at most kMaxHeld per identity, so that a key
// sending frames no one asked for fills only its own share; a frame beyond that is refused. A
// request of round r drops (and counts refused) what is held of rounds before r - 1 and forgets
// their deals: those rounds are over for both nodes. Without DDS Security (identity "") every
// frame passes at once: nothing tells a run's nodes from attackers then (core/dds/run_identity.h).
// (Measured: with this check off, another actor host's key sending well-formed frames of round
// states as "actor-1" changed a secure run's bytes, tests/secure_run_test.cc.)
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

#include "core/actor_identities.h"
#include "core/sampling.h"

namespace clrvis {

template <typename Frame>
class FrameGate {
 public:
  static constexpr size_t kMaxHeld = 4096;  // per identity

  // A status of actor `actor_id` from `identity`: binds the id if it is new; the frames held
  // for it that are now to be taken, in state-id order (those of other identities are refused).
  std::vector<Frame> Announce(const std::string& actor_id, const std::string& identity) {
    if (identity.empty() || !identities_.Claim(actor_id, identity)) return {};
    // the actor's held frames are one run of keys
    return Release(held_.lower_bound(Key(actor_id, "", 0)),
                   [&](const Key& k) { return std::get<0>(k) == actor_id; });
  }

  // A request of round `round` whose work deals (or gives a copy of) slot `first` to actor
  // `second`, for each of `work`: the frames held that are now to be taken.
  std::vector<Frame> Deal(uint32_t round,
                          const std::vector<std::pair<uint32_t, std::string>>& work) {
    if (round < floor_) return {};  // a request of a round already forgotten
    if (round >= 1 && round - 1 > floor_) Forget(round - 1);
    std::set<std::pair<uint32_t, std::string>>& dealt = deals_[round];
    for (const auto& w : work) dealt.insert(w);
    return Release(held_.begin(), [](const Key&) { return true; });
  }

  // A frame of state `state_id` of actor `actor_id` from `identity`: the frame, if it is to be
  // taken now; nothing if it is held or refused.
  std::optional<Frame> Offer(uint64_t state_id, const std::string& actor_id,
                             const std::string& identity, Frame frame) {
    if (identity.empty()) return frame;
    const std::string* owner = identities_.OwnerOf(actor_id);
    if (owner != nullptr && *owner != identity) {
      ++impersonations_;
      return std::nullopt;
    }
    if (owner != nullptr && Dealt(state_id, actor_id)) return frame;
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

  // frames and statuses of an id bound to another identity
  uint64_t impersonations() const { return impersonations_ + identities_.refused(); }
  // frames never dealt to their actor (of a round that is over when refused) or beyond kMaxHeld
  uint64_t foreign() const { return foreign_; }
  uint64_t refused() const { return impersonations() + foreign(); }
  size_t held() const { return held_.size(); }

 private:
  using Key = std::tuple<std::string, std::string, uint64_t>;  // actor, identity, state

  bool Dealt(uint64_t state_id, const std::string& actor_id) const {
    const StatePlace place = PlaceOf(state_id);
    const auto it = deals_.find(static_cast<uint32_t>(place.round));
    return it != deals_.end() && it->second.count({place.slot, actor_id}) != 0;
  }

  // Of the held frames from `it` on, while `in_range`: takes out those now to be taken (their
  // id bound to their identity, their slot dealt to their actor) and those refused (their id
  // bound to another identity); the taken ones in key order.
  template <typename InRange>
  std::vector<Frame> Release(typename std::map<Key, Frame>::iterator it, const InRange& in_range) {
    std::vector<Frame> released;
    while (it != held_.end() && in_range(it->first)) {
      const auto& [actor_id, identity, state_id] = it->first;
      const std::string* owner = identities_.OwnerOf(actor_id);
      const bool ours = owner != nullptr && *owner == identity;
      if (owner == nullptr || (ours && !Dealt(state_id, actor_id))) {
        ++it;
        continue;
      }
      if (ours) {
        released.push_back(std::move(it->second));
      } else {
        ++impersonations_;
      }
      it = Drop(it);
    }
    return released;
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

  ActorIdentities identities_;
  std::map<uint32_t, std::set<std::pair<uint32_t, std::string>>> deals_;  // round -> slot, actor
  uint32_t floor_ = 0;  // rounds before it are forgotten
  std::map<Key, Frame> held_;
  std::map<std::string, size_t> held_of_;  // identity -> frames held
  uint64_t impersonations_ = 0, foreign_ = 0;
};

}  // namespace clrvis
