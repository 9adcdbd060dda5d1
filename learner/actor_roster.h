// ActorRoster: the actors the learner has heard of (by their NodeStatus) and how many
// environments each steps. An actor not heard for `timeout_s` is not live: it is left out of
// rollouts and rounds until it is heard again. Ids are kept in id order, so a list of live
// actors is the same whatever order their statuses arrived in. Not thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace clrvis {

class ActorRoster {
 public:
  explicit ActorRoster(double timeout_s) : timeout_s_(timeout_s) {}

  // An actor's status at `now_s`: it is live, with `envs` environments (clamped to 1..256).
  // Ids that are empty or longer than 128 characters are ignored.
  void Heard(const std::string& actor_id, uint64_t envs, double now_s);

  // The live actors at `now_s`, in id order, and their environments in all.
  std::vector<std::string> Live(double now_s, int* envs = nullptr) const;
  bool IsLive(const std::string& actor_id, double now_s) const;

 private:
  struct Actor {
    double last_seen_s = 0;
    int envs = 1;
  };
  double timeout_s_;
  std::map<std::string, Actor> actors_;
};

}  // namespace clrvis
