// FrameGate: the embedder and the labeler take an actor's frames only under the certificate its
// actor id belongs to (core/actor_identities.h), as the learner does: each actor id is bound to
// the identity whose status first announced it, and a frame of that id from any other identity
// is refused and counted, so that one host's key cannot send the first (or last) copy of
// another actor's frames. A frame that arrives before any status of its actor (two writers: DDS
// gives no order between them) is held until that status comes, at most kMaxHeld frames, one
// per actor, identity and state (a repeated one replaces nothing); a frame beyond that is
// refused. Without DDS Security (identity "") every frame passes at once. (Measured: with this
// check off, another actor host's key sending well-formed frames of round states as "actor-1"
// changed a secure run's bytes, tests/secure_run_test.cc.)
//
// It does not know which actor each slot was dealt to (the learner does: WorkLedger), so a
// holder of one actor's key can still send frames of its own id for any state; the learner then
// never takes them, but these two nodes might. Plain values; not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/actor_identities.h"

namespace clrvis {

template <typename Frame>
class FrameGate {
 public:
  static constexpr size_t kMaxHeld = 4096;

  // A status of actor `actor_id` from `identity`: binds the id if it is new; the frames held for
  // it that are now its own, in state-id order (those of other identities are refused).
  std::vector<Frame> Announce(const std::string& actor_id, const std::string& identity) {
    std::vector<Frame> released;
    if (identity.empty() || !identities_.Claim(actor_id, identity)) return released;
    const std::string& owner = *identities_.OwnerOf(actor_id);
    for (auto it = held_.lower_bound({actor_id, "", 0}); it != held_.end();) {
      if (std::get<0>(it->first) != actor_id) break;
      if (std::get<1>(it->first) == owner) {
        released.push_back(std::move(it->second));
      } else {
        ++refused_;
      }
      it = held_.erase(it);
    }
    return released;
  }

  // A frame of state `state_id` of actor `actor_id` from `identity`: the frame, if it is to be
  // taken now; nothing if it is held or refused.
  std::optional<Frame> Offer(uint64_t state_id, const std::string& actor_id,
                             const std::string& identity, Frame frame) {
    if (identity.empty()) return frame;
    if (const std::string* owner = identities_.OwnerOf(actor_id); owner != nullptr) {
      if (*owner == identity) return frame;
      ++refused_;
      return std::nullopt;
    }
    const auto key = std::make_tuple(actor_id, identity, state_id);
    if (held_.count(key) == 0) {
      if (held_.size() >= kMaxHeld) {
        ++refused_;
        return std::nullopt;
      }
      held_.emplace(key, std::move(frame));
    }
    return std::nullopt;
  }

  // frames refused (of an id bound to another identity, or beyond kMaxHeld) and statuses
  // refused (of an id bound to another identity)
  uint64_t refused() const { return refused_ + identities_.refused(); }
  size_t held() const { return held_.size(); }

 private:
  ActorIdentities identities_;
  std::map<std::tuple<std::string, std::string, uint64_t>, Frame> held_;  // actor, identity, state
  uint64_t refused_ = 0;
};

}  // namespace clrvis
