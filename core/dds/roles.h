// The roles of a run's participants and the topics each may publish and subscribe: who may
// say what (docs/design.md, "Topics and QoS"). DDS Security's permissions grant each
// role exactly these topics (deploy/security/security_documents.h); the same table says which
// role's writer a control sample must come from.
#pragma once

#include <string>
#include <vector>

namespace clrvis::dds {

struct RoleTopics {
  std::string role;  // "learner", "actor", ...: an identity of a keystore
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
  // the node roles whose NodeStatus this one works from, not only shows: the learner's roster
  // takes actors' statuses (the embedder's and labeler's frame gates take the learner's word
  // for an actor's certificate from its requests, core/frame_gate.h: no status of theirs)
  std::vector<std::string> works_from_status_of;
};

// learner, embedder, labeler, actor; launcher (the run's own view of NodeStatus); recorder
// (subscribes to every topic) and replayer (publishes every topic). The order is part of the
// wire: a role's place in it is its code in a run's GUID prefixes (core/dds/run_identity.h).
const std::vector<RoleTopics>& Roles();

// The role named `role`, or nullptr.
const RoleTopics* FindRole(const std::string& role);

// Whether `role` may publish `topic`.
bool MayPublish(const std::string& role, const std::string& topic);

// Whether `role` is one of a run's own nodes: learner, embedder, labeler or actor.
bool IsNodeRole(const std::string& role);

// The roles of a run's own nodes (learner, embedder, labeler, actor) that subscribe `topic`, in
// the table's order: whom a writer of it waits for (a recorder or a launcher is none of them).
std::vector<std::string> NodeReadersOf(const std::string& topic);

// The node roles `role` works with: those that publish a topic it subscribes or subscribe one it
// publishes, NodeStatus aside (every node speaks it), in the table's order. A node waits to
// meet each of them (core/dds/peer_watch.h).
std::vector<std::string> PeersOf(const std::string& role);

// The topics `role` shares with `peer`: those `peer` publishes and `role` subscribes, or `role`
// publishes and `peer` subscribes, in the table's topic order; NodeStatus only if one of the two
// works from the other's status (works_from_status_of): a roster whose actors' statuses never
// match would never deal them work, so the watch makes a new participant instead.
std::vector<std::string> SharedTopics(const std::string& role, const std::string& peer);

// Capture partitions: those whose name starts with kCapturePartitionPrefix ("capture-ours").
// Under DDS Security a replayer may publish only in them (its permissions say so,
// deploy/security/security_documents.h) and a run's partition is never one, so no replayed capture
// reaches a live run's readers.
inline constexpr char kCapturePartitionPrefix[] = "capture-";
bool IsCapturePartition(const std::string& partition);

// The partition the standing permissions of an identity with per-run grants only (`clrvis
// security add --per-run-only`) name, and no run's participant may join (Participant::Create
// refuses it): such a key, stolen with its permissions, joins no run; each run it is to serve
// grants it that run's partition (`clrvis run --permissions-ca`, `clrvis security grant`).
// (Fast DDS 2.9.1 refuses an empty <partitions/> and reads a missing one as the default
// partition "", so a name is needed.)
inline constexpr char kNoRunPartition[] = "clrvis-granted-per-run";

// The partitions `role`'s standing permissions grant (deploy/security/security_documents.h): a
// replayer's, the capture partitions ("capture-*"); any other role's, every partition ("*": a
// run's is random, and `clrvis run --permissions-ca` narrows it to one run's), or, with
// `per_run_only`, kNoRunPartition alone.
std::vector<std::string> StandingPartitionsOf(const std::string& role, bool per_run_only = false);

// "learner, embedder, ...": for messages.
std::string RoleNames();

}  // namespace clrvis::dds
