#include "deploy/experiment/plan_record.h"

#include <openssl/evp.h>

#include <nlohmann/json.hpp>

#include "core/files.h"

namespace clrvis::cli {
namespace {

using nlohmann::json;

// the options that shape the jobs (not the folder), as JSON in a fixed order
json OptionsJson(const ExperimentPlanOptions& o) {
  json seconds = json::object();
  for (const auto& [m, s] : o.ranking_seconds) seconds[std::to_string(m)] = s;
  return {{"mode", ExperimentModeName(o.mode)},
          {"seeds", o.seeds},
          {"drlhp_totals", o.drlhp_totals},
          {"clrvis_rounds", o.clrvis_rounds},
          {"ranked_clusters", o.ranked_clusters},
          {"drlhp_per_round", o.drlhp_per_round},
          {"ranking_seconds", seconds},
          {"oracle", o.oracle},
          {"drlhp_training", o.drlhp_training},
          {"noise_percent", o.noise_percent},
          {"noise_kind", o.noise_kind},
          {"drlhp_selection", o.drlhp_selection},
          {"drlhp_epochs_per_round", o.drlhp_epochs_per_round},
          {"comparison_seconds", o.comparison_seconds},
          {"first_seed", o.first_seed}};
}

std::string Sha256Hex(const std::string& text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_Digest(text.data(), text.size(), digest, &n, EVP_sha256(), nullptr);
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < n; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

// the shell's single quotes around `s`
std::string Quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Status Malformed(const std::string& path, const std::string& field, const std::string& want) {
  return InvalidArgument(path + ": field '" + field + "': expected " + want +
                         " (a plan.json of `clrvis experiment --plan`)");
}

}  // namespace

std::string PlanDigest(const ExperimentPlanOptions& options, const std::string& config_text) {
  return Sha256Hex(json{{"config", config_text}, {"options", OptionsJson(options)}}.dump());
}

PlanRecord MakePlanRecord(const ExperimentPlanOptions& options, const std::string& config_text,
                          const RunConfig& base, const std::vector<JobSpec>& jobs,
                          const std::string& clrvis) {
  PlanRecord r;
  r.digest = PlanDigest(options, config_text);
  r.config_text = config_text;
  r.options = options;
  r.build = JobBuild::Of(ThisBuild());
  r.clrvis = clrvis;
  for (const JobSpec& j : jobs) {
    const int rounds = j.method.takes_feedback() ? j.rounds : 0;
    const int64_t steps = j.method.takes_feedback()
                              ? static_cast<int64_t>(j.rounds) * base.learner.feedback_interval
                              : base.learner.total_steps();
    r.jobs.push_back({j.name, j.method.Name(), j.seed, rounds, steps});
  }
  return r;
}

Status WritePlanRecord(const std::string& out, const PlanRecord& r) {
  json jobs = json::array();
  for (const PlannedJob& j : r.jobs) {
    jobs.push_back({{"name", j.name},
                    {"method", j.method},
                    {"seed", j.seed},
                    {"rounds", j.rounds},
                    {"env_steps", j.env_steps}});
  }
  const json record = {
      {"digest", r.digest},
      {"config_file", r.options.config},
      {"config", r.config_text},
      {"options", OptionsJson(r.options)},
      {"build",
       {{"commit", r.build.commit}, {"flavour", r.build.flavour}, {"binary", r.build.binary}}},
      {"clrvis", r.clrvis},
      {"jobs", jobs}};
  CLRVIS_RETURN_IF_ERROR(ReplaceFile(out + "/config.yaml", r.config_text));
  return ReplaceFile(out + "/plan.json", record.dump(1) + "\n");
}

StatusOr<PlanRecord> ReadPlanRecord(const std::string& out) {
  const std::string path = out + "/plan.json";
  if (!PathExists(path)) return NotFound("'" + out + "' holds no plan.json");
  CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(path, 64 << 20));
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return Malformed(path, "(the file)", "a JSON object");
  auto string_of = [&](const json& o, const char* f, std::string* v) -> Status {
    if (!o.contains(f) || !o[f].is_string()) return Malformed(path, f, "a string");
    *v = o[f].get<std::string>();
    return Status::Ok();
  };
  PlanRecord r;
  CLRVIS_RETURN_IF_ERROR(string_of(j, "digest", &r.digest));
  CLRVIS_RETURN_IF_ERROR(string_of(j, "config", &r.config_text));
  CLRVIS_RETURN_IF_ERROR(string_of(j, "config_file", &r.options.config));
  CLRVIS_RETURN_IF_ERROR(string_of(j, "clrvis", &r.clrvis));
  if (!j.contains("build") || !j["build"].is_object()) return Malformed(path, "build", "an object");
  CLRVIS_RETURN_IF_ERROR(string_of(j["build"], "commit", &r.build.commit));
  CLRVIS_RETURN_IF_ERROR(string_of(j["build"], "flavour", &r.build.flavour));
  CLRVIS_RETURN_IF_ERROR(string_of(j["build"], "binary", &r.build.binary));
  if (!j.contains("options") || !j["options"].is_object()) {
    return Malformed(path, "options", "an object");
  }
  const json& o = j["options"];
  try {
    const std::optional<ExperimentMode> mode = ExperimentModeOf(o.at("mode").get<std::string>());
    if (!mode) return Malformed(path, "options.mode", "short, long, break-even, ablation or noise");
    r.options.mode = *mode;
    r.options.seeds = o.at("seeds").get<int>();
    r.options.drlhp_totals = o.at("drlhp_totals").get<std::vector<int64_t>>();
    r.options.clrvis_rounds = o.at("clrvis_rounds").get<int>();
    r.options.ranked_clusters = o.at("ranked_clusters").get<std::vector<int>>();
    r.options.drlhp_per_round = o.at("drlhp_per_round").get<std::vector<int>>();
    for (const auto& [m, s] : o.at("ranking_seconds").items()) {
      r.options.ranking_seconds[std::stoi(m)] = s.get<double>();
    }
    r.options.oracle = o.at("oracle").get<bool>();
    r.options.drlhp_training = o.at("drlhp_training").get<std::string>();
    r.options.noise_percent = o.at("noise_percent").get<std::vector<int>>();
    r.options.noise_kind = o.at("noise_kind").get<std::string>();
    r.options.drlhp_selection = o.at("drlhp_selection").get<std::string>();
    r.options.drlhp_epochs_per_round = o.at("drlhp_epochs_per_round").get<int>();
    r.options.comparison_seconds = o.at("comparison_seconds").get<double>();
    r.options.first_seed = o.at("first_seed").get<int>();
    for (const json& job : j.at("jobs")) {
      r.jobs.push_back({job.at("name").get<std::string>(), job.at("method").get<std::string>(),
                        job.at("seed").get<int>(), job.at("rounds").get<int>(),
                        job.at("env_steps").get<int64_t>()});
    }
  } catch (const std::exception& e) {
    return Malformed(path, "options or jobs", std::string("their fields (") + e.what() + ")");
  }
  if (r.options.seeds < 1 || r.options.seeds > 100) {
    return Malformed(path, "options.seeds", "1 to 100");
  }
  if (r.options.first_seed < 0 || r.options.first_seed > 1000000) {
    return Malformed(path, "options.first_seed", "0 to 1000000");
  }
  if (PlanDigest(r.options, r.config_text) != r.digest) {
    return Malformed(path, "digest", "the digest of its config and options (the file was edited)");
  }
  return r;
}

std::vector<std::string> PlanLines(const std::string& out, const PlanRecord& r) {
  std::vector<std::string> lines;
  for (const PlannedJob& j : r.jobs) {
    std::string cost = j.rounds > 0 ? std::to_string(j.rounds) + " rounds, " : "";
    cost += std::to_string(j.env_steps) + " env steps";
    lines.push_back(Quoted(r.clrvis) + " experiment --from " + Quoted(out) + " --plan-id " +
                    r.digest + " --job " + j.name + "  # seed " + std::to_string(j.seed) + " · " +
                    j.method + " · " + cost);
  }
  return lines;
}

}  // namespace clrvis::cli
