// NodeTable: what `clrvis status` (and the dashboard) know of a run's nodes: the last
// NodeStatus of each (by the participant that wrote it, so two runs' "learner"s on one domain,
// or a restarted node and its predecessor, stay apart), the host its participant announced,
// and when it was heard. Rendered as a text table (like `ros2 node list` + `top`) or JSON.
//
// Statuses come from the network: every string is cut to a displayable length and its control
// characters replaced (a status cannot move a terminal's cursor), at most kMaxCounters counters
// are kept, at most kMaxNodes nodes (the one heard longest ago makes room). A node not heard
// for kForgetAfter is dropped. Plain value; not thread-safe.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "core/node_report.h"

namespace clrvis::cli {

class NodeTable {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr size_t kMaxNodes = 256;
  static constexpr size_t kMaxCounters = 64;
  static constexpr size_t kMaxText = 160;
  static constexpr std::chrono::seconds kForgetAfter{60};

  struct Row {
    std::string writer;    // the participant's GUID prefix (hex): the row's key
    std::string host;      // "" if it announced none
    std::string identity;  // its certificate's name under DDS Security, else ""
    NodeReport report;
    Clock::time_point heard;
  };

  // `writer`: the GUID prefix of the participant that wrote it; `identity`: the name of its
  // authenticated certificate (Participant::WriterOf), if any.
  void Add(const std::string& writer, const std::string& host, NodeReport report,
           Clock::time_point now, const std::string& identity = "");
  void Forget(Clock::time_point now);  // the nodes not heard for kForgetAfter
  // by role (learner, embedder, labeler, actor, others), then node id
  std::vector<Row> Rows() const;
  size_t size() const { return rows_.size(); }

  // Columns NODE ROLE HOST HEALTH ROUND AGE, the role's key counters, the detail; under DDS
  // Security CERTIFICATE after HOST.
  std::string Text(Clock::time_point now) const;
  // [{"node_id", "role", "host", "identity", "health", "round", "age_s", "detail",
  //   "counters": {...}}, ...]
  std::string Json(Clock::time_point now) const;

 private:
  std::map<std::string, Row> rows_;
};

// `text` cut to `limit` bytes with every byte outside printable ASCII replaced by '?'.
std::string Displayable(const std::string& text, size_t limit = NodeTable::kMaxText);

}  // namespace clrvis::cli
