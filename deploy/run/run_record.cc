#include "deploy/run/run_record.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/files.h"

namespace clrvis::cli {
namespace {

nlohmann::json ToJson(const BuildInfo& b) {
  return {{"version", b.version},    {"commit", b.commit}, {"compiler", b.compiler},
          {"flags", b.flags},        {"isa", b.isa},       {"cpu", b.cpu},
          {"binary_crc32", b.binary}};
}

BuildInfo BuildOf(const nlohmann::json& j) {
  BuildInfo b;
  b.version = j.value("version", "");
  b.commit = j.value("commit", "");
  b.compiler = j.value("compiler", "");
  b.flags = j.value("flags", "");
  b.isa = j.value("isa", "");
  b.cpu = j.value("cpu", "");
  b.binary = j.value("binary_crc32", "");
  return b;
}

}  // namespace

Status WriteRunRecord(const std::string& run_dir, const RunRecord& r) {
  nlohmann::json j = {{"build", ToJson(r.build)},
                      {"config", r.config},
                      {"seed", r.seed},
                      {"layout", {{"actors", r.actors}, {"envs", r.envs}}},
                      {"local_actors", r.local_actors},
                      {"resumed_with", nlohmann::json::array()}};
  for (const BuildInfo& b : r.resumed_with) j["resumed_with"].push_back(ToJson(b));
  return ReplaceFile(run_dir + "/repeat.json", j.dump(1) + "\n");
}

StatusOr<RunRecord> ReadRunRecord(const std::string& run_dir) {
  const std::string path = run_dir + "/repeat.json";
  std::ifstream in(path);
  if (!in) return NotFound("'" + path + "' is missing: not a run folder of clrvis run");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("build") || !j["build"].is_object() ||
      !j.contains("layout") || !j["layout"].is_object()) {
    return InvalidArgument("'" + path +
                           "' is not a run record (expected build, config, seed, "
                           "layout, local_actors)");
  }
  RunRecord r;
  try {
    r.build = BuildOf(j["build"]);
    r.config = j.value("config", "config.yaml");
    r.seed = j.value("seed", uint64_t{0});
    r.actors = j["layout"].value("actors", 1);
    r.envs = j["layout"].value("envs", 1);
    r.local_actors = j.value("local_actors", 1);
    if (j.contains("resumed_with") && j["resumed_with"].is_array()) {
      for (const auto& b : j["resumed_with"]) r.resumed_with.push_back(BuildOf(b));
    }
  } catch (const nlohmann::json::exception& e) {
    return InvalidArgument("'" + path + "': " + e.what());
  }
  if (r.config.empty() || r.config.find('/') != std::string::npos || r.local_actors < 0) {
    return InvalidArgument("'" + path + "' names config '" + r.config + "' and " +
                           std::to_string(r.local_actors) +
                           " local actors (expected a file of the folder, >= 0)");
  }
  return r;
}

}  // namespace clrvis::cli
