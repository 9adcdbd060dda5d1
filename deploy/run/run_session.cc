#include "deploy/run/run_session.h"

#include <nlohmann/json.hpp>

#include "core/files.h"

namespace clrvis::cli {

Status WriteSession(const std::string& run_dir, const dds::DdsOverrides& dds) {
  const nlohmann::ordered_json session = {{"domain", dds.domain_id},
                                          {"partition", dds.partition},
                                          {"run_id", dds.run_id},
                                          {"keystore", dds.keystore},
                                          {"peers", dds.peers},
                                          {"discovery_server", dds.discovery_server},
                                          {"loopback_only", dds.loopback_only},
                                          {"insecure", dds.insecure}};
  return ReplaceFile(run_dir + "/session.json", session.dump(1) + "\n", 0600);
}

StatusOr<dds::DdsOverrides> ReadSession(const std::string& run_dir) {
  const std::string path = run_dir + "/session.json";
  if (!PathExists(path)) {
    return NotFound("'" + path +
                    "' does not exist: not the folder of a run started by this "
                    "version of clrvis run (give --domain and --partition instead)");
  }
  CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(path, 1 << 16));
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return InvalidArgument("'" + path + "' is not a JSON object");
  dds::DdsOverrides o;
  auto field = [&](const char* name, auto* out, bool (nlohmann::json::*is)() const,
                   const char* expected) -> Status {
    if (!j.contains(name)) return Status::Ok();
    if (!(j[name].*is)()) {
      return InvalidArgument("'" + path + "': field '" + name + "' must be " + expected);
    }
    *out = j[name].get<std::remove_pointer_t<decltype(out)>>();
    return Status::Ok();
  };
  CLRVIS_RETURN_IF_ERROR(
      field("domain", &o.domain_id, &nlohmann::json::is_number_integer, "an integer"));
  if (o.domain_id < 0 || o.domain_id > 232) {
    return InvalidArgument("'" + path + "': field 'domain' must be a DDS domain (0..232)");
  }
  CLRVIS_RETURN_IF_ERROR(field("partition", &o.partition, &nlohmann::json::is_string, "a string"));
  CLRVIS_RETURN_IF_ERROR(field("run_id", &o.run_id, &nlohmann::json::is_string, "a string"));
  if (!o.run_id.empty()) CLRVIS_RETURN_IF_ERROR(dds::ParseRunId(o.run_id).status());
  CLRVIS_RETURN_IF_ERROR(field("keystore", &o.keystore, &nlohmann::json::is_string, "a string"));
  CLRVIS_RETURN_IF_ERROR(
      field("discovery_server", &o.discovery_server, &nlohmann::json::is_string, "a string"));
  CLRVIS_RETURN_IF_ERROR(
      field("loopback_only", &o.loopback_only, &nlohmann::json::is_boolean, "true or false"));
  CLRVIS_RETURN_IF_ERROR(
      field("insecure", &o.insecure, &nlohmann::json::is_boolean, "true or false"));
  if (j.contains("peers")) {
    if (!j["peers"].is_array()) {
      return InvalidArgument("'" + path + "': field 'peers' must be a list of hosts");
    }
    for (const auto& p : j["peers"]) {
      if (!p.is_string()) {
        return InvalidArgument("'" + path + "': field 'peers' must be a list of hosts");
      }
      o.peers.push_back(p.get<std::string>());
    }
  }
  return o;
}

}  // namespace clrvis::cli
