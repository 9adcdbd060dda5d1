// NodeReport: what a node says about itself: its role and id, the feedback round it is at, its
// health and the counters that say what it has done (steps, chunks, frames, samples dropped as
// stale or malformed, ...). Every node publishes it about once a second as NodeStatus
// (core/dds/node_status_msg.h converts) and, when it stops, writes its last one to a status file
// (`--status-file`; `clrvis run` gives each node RUN/logs/NODE.status.json) that scripts and
// tests read instead of the node's log. Plain value; thread-compatible.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"

namespace clrvis {

// The learner's NodeStatus names each actor it holds suspect (learner/actor_roster.h) by a
// counter "suspect:ACTOR_ID" (seconds since); the actor reads its own and says it is degraded.
inline constexpr char kSuspectCounterPrefix[] = "suspect:";

// The human labeler's NodeStatus says its labeling page's port and the round the page shows;
// the launcher shows the page's address, with its token, from them (deploy/run/page_announcer.h).
inline constexpr char kPagePortCounter[] = "page_port";
inline constexpr char kPageRoundCounter[] = "page_round";

enum class Health { kStarting, kOk, kDegraded, kStopping };
const char* HealthName(Health health);  // "starting", "ok", "degraded", "stopping"

struct NodeReport {
  std::string role;     // "learner", "actor", "embedder", "labeler"
  std::string node_id;  // unique in the run ("actor-0")
  uint32_t round = 0;
  Health health = Health::kOk;
  std::string detail;  // one line for people
  std::vector<std::pair<std::string, uint64_t>> counters;

  void Add(const std::string& name, uint64_t value) { counters.emplace_back(name, value); }
  std::optional<uint64_t> Counter(const std::string& name) const;

  std::string ToJson() const;
  // The error names `what` (a file) and the field that is wrong.
  static StatusOr<NodeReport> FromJson(const std::string& text, const std::string& what);
};

// Writes the report as JSON to `path`, atomically (core/files.h ReplaceFile).
Status WriteReport(const NodeReport& report, const std::string& path);
StatusOr<NodeReport> ReadReport(const std::string& path);

}  // namespace clrvis
