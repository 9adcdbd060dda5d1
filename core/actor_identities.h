// ActorIdentities: which certificate speaks for which actor id, under DDS Security. An actor id
// belongs to the identity (core/dds/identity_roster.h: the authenticated certificate of the
// writer) whose status first announced it; from then on a status, chunk or frame of that id
// from any other identity is refused and counted, so one host's key cannot keep another host's
// dead actor "live", nor send the first copy of its work. Without DDS Security (identity "")
// nothing is bound: a run id tells a run's nodes from strangers, not from attackers
// (core/dds/run_identity.h).
//
// At most kMaxActors ids are bound (ids come from outside); a binding lasts the run, so an
// actor restarted under its own certificate keeps its id. Plain values; not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace clrvis {

class ActorIdentities {
 public:
  static constexpr size_t kMaxActors = 4096;

  // A status of `actor_id` from `identity`: binds the id if it is new. Whether the status is
  // the id's own (else it is counted as refused).
  bool Claim(const std::string& actor_id, const std::string& identity);
  // Whether work of `actor_id` from `identity` is the id's own: the id is bound to `identity`
  // (without DDS Security: always). Refusals are counted.
  bool Speaks(const std::string& actor_id, const std::string& identity);

  // The identity `actor_id` is bound to, or nullptr if it is not (yet).
  const std::string* OwnerOf(const std::string& actor_id) const {
    const auto it = owner_.find(actor_id);
    return it == owner_.end() ? nullptr : &it->second;
  }

  // statuses, chunks and frames refused: of an id bound to another identity, or not bound
  uint64_t refused() const { return refused_; }

 private:
  std::map<std::string, std::string> owner_;  // actor id -> identity
  uint64_t refused_ = 0;
};

}  // namespace clrvis
