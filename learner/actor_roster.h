// ActorRoster: the actors the learner has heard of (by their NodeStatus). An actor not heard
// for `timeout_s` is not live: it is left out of rollouts and rounds until it is heard again.
// An actor that is live but sat on its work past the deadline (learner/work_ledger.h) is
// suspect: it is dealt no work of its own while an actor that is not is live, only a copy of
// another's (on probation: the learner keeps whichever copy comes first, the same bytes), until
// it delivers again.
// Ids are kept in id order, so a list of live actors is the same whatever order their statuses
// arrived in. Which actors are live decides only who does the work, never what it computes
// (the run's slots do: core/rollout_slot.h). Not thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

class ActorRoster {
 public:
  explicit ActorRoster(double timeout_s) : timeout_s_(timeout_s) {}

  // An actor's status at `now_s`: it is live. Ids that are empty or longer than 128
  // characters are ignored.
  void Heard(const std::string& actor_id, double now_s);

  // The live actors at `now_s`, in id order.
  std::vector<std::string> Live(double now_s) const;
  bool IsLive(const std::string& actor_id, double now_s) const;

  // `actor_id` held work past its deadline at `now_s` (a suspect stays one from the first time).
  void Suspect(const std::string& actor_id, double now_s);
  // Work from `actor_id` arrived: it is not suspect any more.
  void Delivered(const std::string& actor_id) { suspect_since_s_.erase(actor_id); }
  bool IsSuspect(const std::string& actor_id) const {
    return suspect_since_s_.count(actor_id) != 0;
  }
  // the suspects, each with when it became one, in id order
  const std::map<std::string, double>& suspects() const { return suspect_since_s_; }
  // The live actors to deal new work to, in id order: those not suspect, or every live one if
  // all of them are (the work has to go somewhere).
  std::vector<std::string> Dealable(double now_s) const;
  // The live suspects while Dealable() holds others, in id order: each is given a copy of
  // another actor's unit, so it can deliver and be trusted again.
  std::vector<std::string> OnProbation(double now_s) const;

  // Whether `expected` actors are live at `now_s`; false while fewer are, for up to `wait_s`
  // of `waited_s`, then an error saying how many are missing and which were heard.
  StatusOr<bool> AllHere(int expected, double now_s, double waited_s, double wait_s) const;

 private:
  double timeout_s_;
  std::map<std::string, double> last_seen_s_;
  std::map<std::string, double> suspect_since_s_;
};

}  // namespace clrvis
