#include "deploy/run/node_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace clrvis::cli {
namespace {

int RoleOrder(const std::string& role) {
  static const char* const kOrder[] = {"learner", "embedder", "labeler", "actor"};
  for (int i = 0; i < 4; ++i) {
    if (role == kOrder[i]) return i;
  }
  return 4;
}

// The counters that say what a node of `role` is doing, in the table's order.
std::vector<std::string> KeyCounters(const std::string& role) {
  if (role == "learner") return {"env_steps", "total_steps", "updates", "rankings", "live_actors"};
  if (role == "embedder") return {"round_frames", "round_frames_wanted", "train_step", "maps"};
  if (role == "labeler") return {"maps_answered", "rankings_logged", "waiting_for_person_s"};
  if (role == "actor") return {"steps", "chunks", "frames"};
  return {};
}

double AgeSeconds(const NodeTable::Row& row, NodeTable::Clock::time_point now) {
  return std::max(0.0, std::chrono::duration<double>(now - row.heard).count());
}

}  // namespace

std::string Displayable(const std::string& text, size_t limit) {
  std::string out = text.substr(0, limit);
  for (char& c : out) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) c = '?';
  }
  return out;
}

void NodeTable::Add(const std::string& writer, const std::string& host, NodeReport report,
                    Clock::time_point now, const std::string& identity) {
  report.role = Displayable(report.role, 32);
  report.node_id = Displayable(report.node_id, 48);
  report.detail = Displayable(report.detail);
  if (report.counters.size() > kMaxCounters) report.counters.resize(kMaxCounters);
  for (auto& counter : report.counters) counter.first = Displayable(counter.first, 48);
  if (rows_.count(writer) == 0 && rows_.size() >= kMaxNodes) {
    const auto oldest = std::min_element(
        rows_.begin(), rows_.end(),
        [](const auto& a, const auto& b) { return a.second.heard < b.second.heard; });
    rows_.erase(oldest);
  }
  // a participant that left is no longer discovered: its host stays the one it announced
  std::string known_host = Displayable(host, 64);
  if (const auto it = rows_.find(writer); known_host.empty() && it != rows_.end()) {
    known_host = it->second.host;
  }
  rows_[writer] =
      Row{writer, std::move(known_host), Displayable(identity, 64), std::move(report), now};
}

void NodeTable::Forget(Clock::time_point now) {
  for (auto it = rows_.begin(); it != rows_.end();) {
    it = now - it->second.heard > kForgetAfter ? rows_.erase(it) : std::next(it);
  }
}

std::vector<NodeTable::Row> NodeTable::Rows() const {
  std::vector<Row> rows;
  for (const auto& [writer, row] : rows_) rows.push_back(row);
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    const int ra = RoleOrder(a.report.role), rb = RoleOrder(b.report.role);
    if (ra != rb) return ra < rb;
    if (a.report.node_id != b.report.node_id) return a.report.node_id < b.report.node_id;
    return a.writer < b.writer;
  });
  return rows;
}

std::string NodeTable::Text(Clock::time_point now) const {
  const std::vector<Row> rows = Rows();
  size_t id_width = 4, host_width = 4, identity_width = 0;
  for (const Row& r : rows) {
    id_width = std::max(id_width, r.report.node_id.size());
    host_width = std::max(host_width, r.host.size());
    if (!r.identity.empty()) identity_width = std::max<size_t>(11, r.identity.size());
  }
  // the certificate column only under DDS Security
  const auto identity_cell = [identity_width](const std::string& text) {
    if (identity_width == 0) return std::string();
    return text + std::string(identity_width - std::min(identity_width, text.size()) + 2, ' ');
  };
  char line[512];
  std::snprintf(line, sizeof(line), "%-*s  %-8s  %-*s  %s%-8s  %5s  %6s  %s\n",
                static_cast<int>(id_width), "NODE", "ROLE", static_cast<int>(host_width), "HOST",
                identity_cell("CERTIFICATE").c_str(), "HEALTH", "ROUND", "AGE",
                "COUNTERS · DETAIL");
  std::string out = line;
  for (const Row& r : rows) {
    std::string counters;
    for (const std::string& name : KeyCounters(r.report.role)) {
      if (const auto value = r.report.Counter(name)) {
        counters += (counters.empty() ? "" : " ") + name + "=" + std::to_string(*value);
      }
    }
    std::snprintf(line, sizeof(line), "%-*s  %-8s  %-*s  %s%-8s  %5u  %5.1fs  ",
                  static_cast<int>(id_width), r.report.node_id.c_str(), r.report.role.c_str(),
                  static_cast<int>(host_width), r.host.empty() ? "?" : r.host.c_str(),
                  identity_cell(r.identity.empty() ? "?" : r.identity).c_str(),
                  HealthName(r.report.health), r.report.round, AgeSeconds(r, now));
    out += line + counters + (r.report.detail.empty() ? "" : " · " + r.report.detail) + "\n";
  }
  if (rows.empty()) out += "(no node heard yet)\n";
  return out;
}

std::string NodeTable::Json(Clock::time_point now) const {
  nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
  for (const Row& r : Rows()) {
    nlohmann::ordered_json counters = nlohmann::ordered_json::object();
    for (const auto& [name, value] : r.report.counters) counters[name] = value;
    nodes.push_back({{"node_id", r.report.node_id},
                     {"role", r.report.role},
                     {"host", r.host},
                     {"identity", r.identity},
                     {"health", HealthName(r.report.health)},
                     {"round", r.report.round},
                     {"age_s", std::round(AgeSeconds(r, now) * 10) / 10},
                     {"detail", r.report.detail},
                     {"counters", counters}});
  }
  return nodes.dump();
}

}  // namespace clrvis::cli
