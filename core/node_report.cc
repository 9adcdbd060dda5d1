#include "core/node_report.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/files.h"

namespace clrvis {
namespace {

constexpr const char* kHealthNames[] = {"starting", "ok", "degraded", "stopping"};

}  // namespace

const char* HealthName(Health health) { return kHealthNames[static_cast<int>(health)]; }

std::optional<uint64_t> NodeReport::Counter(const std::string& name) const {
  for (const auto& [n, value] : counters) {
    if (n == name) return value;
  }
  return std::nullopt;
}

std::string NodeReport::ToJson() const {
  nlohmann::ordered_json counter_values = nlohmann::ordered_json::object();
  for (const auto& [name, value] : counters) counter_values[name] = value;
  const nlohmann::ordered_json j = {{"role", role},     {"node_id", node_id},
                                    {"round", round},   {"health", HealthName(health)},
                                    {"detail", detail}, {"counters", counter_values}};
  return j.dump(1) + "\n";
}

StatusOr<NodeReport> NodeReport::FromJson(const std::string& text, const std::string& what) {
  const nlohmann::ordered_json j =
      nlohmann::ordered_json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return InvalidArgument(what + ": not a JSON object");
  NodeReport r;
  try {
    r.role = j.at("role").get<std::string>();
    r.node_id = j.at("node_id").get<std::string>();
    r.round = j.at("round").get<uint32_t>();
    r.detail = j.at("detail").get<std::string>();
    const std::string health = j.at("health").get<std::string>();
    bool known = false;
    for (int h = 0; h < 4; ++h) {
      if (health == kHealthNames[h]) r.health = static_cast<Health>(h), known = true;
    }
    if (!known) return InvalidArgument(what + ": field 'health' is '" + health + "'");
    for (const auto& [name, value] : j.at("counters").items()) {
      r.Add(name, value.get<uint64_t>());
    }
  } catch (const nlohmann::json::exception& e) {
    return InvalidArgument(what + ": " + e.what());
  }
  return r;
}

Status WriteReport(const NodeReport& report, const std::string& path) {
  return ReplaceFile(path, report.ToJson());
}

StatusOr<NodeReport> ReadReport(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound("cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return NodeReport::FromJson(text.str(), path);
}

}  // namespace clrvis
