// ActorRoster: the actors the learner has heard of (by their NodeStatus). An actor not heard
// for `timeout_s` is not live: it is left out of rollouts and rounds until it is heard again.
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

  // Whether `expected` actors are live at `now_s`; false while fewer are, for up to `wait_s`
  // of `waited_s`, then an error saying how many are missing and which were heard.
  StatusOr<bool> AllHere(int expected, double now_s, double waited_s, double wait_s) const;

 private:
  double timeout_s_;
  std::map<std::string, double> last_seen_s_;
};

}  // namespace clrvis
