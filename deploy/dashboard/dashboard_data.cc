#include "deploy/dashboard/dashboard_data.h"

#include <dirent.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "deploy/run/csv_table.h"

namespace clrvis::cli {
namespace {

using Json = nlohmann::ordered_json;

// The file's rows, or none if it is missing or larger than kMaxFileBytes.
CsvTable ReadBounded(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || static_cast<uint64_t>(st.st_size) > kMaxFileBytes) {
    return {};
  }
  return ReadCsv(path);
}

Json Number(const std::string& field) {
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end == field.c_str() || *end != '\0' || !std::isfinite(v)) return nullptr;
  return v;
}

// The columns `names` of `table` (rows 1..), thinned to at most kMaxPoints rows, the last one
// kept; a column the header lacks is all null.
Json Columns(const CsvTable& table, const std::vector<std::string>& names) {
  Json out = Json::object();
  for (const std::string& n : names) out[n] = Json::array();
  if (table.size() < 2) return out;
  const size_t rows = table.size() - 1;
  const size_t stride = (rows + kMaxPoints - 1) / kMaxPoints;
  std::vector<int> index;
  for (const std::string& n : names) index.push_back(CsvColumn(table[0], n));
  auto add = [&](size_t row) {
    for (size_t k = 0; k < names.size(); ++k) {
      const int c = index[k];
      const auto& fields = table[row];
      out[names[k]].push_back(c >= 0 && static_cast<size_t>(c) < fields.size()
                                  ? Number(fields[static_cast<size_t>(c)])
                                  : Json(nullptr));
    }
  };
  size_t last = 0;
  for (size_t r = 1; r <= rows; r += stride) add(last = r);
  if (last != rows) add(rows);
  return out;
}

// The highest NNN of RUN/maps/round_NNN.csv, or -1.
int LatestMap(const std::string& maps) {
  int latest = -1;
  DIR* dir = opendir(maps.c_str());
  if (dir == nullptr) return latest;
  while (dirent* e = readdir(dir)) {
    int round = -1;
    char tail[8] = {};
    if (std::sscanf(e->d_name, "round_%d.cs%1s", &round, tail) == 2 && round > latest) {
      latest = round;
    }
  }
  closedir(dir);
  return latest;
}

}  // namespace

std::string DashboardJson(const DashboardSources& s, const NodeTable& nodes,
                          NodeTable::Clock::time_point now) {
  Json j = Json::object();
  j["run"] = {{"env", s.env}, {"labeler", s.labeler}, {"rounds", s.rounds}};
  j["curve"] = Columns(ReadBounded(s.run_dir + "/curve.csv"), {"env_steps", "oracle_return"});
  j["rounds"] = Columns(
      ReadBounded(s.run_dir + "/metrics.csv"),
      {"round", "human_seconds", "env_steps", "oracle_return", "agreement", "heldout_agreement"});
  Json oracle = nullptr;
  if (!s.oracle_dir.empty()) {
    const CsvTable table = ReadBounded(s.oracle_dir + "/curve.csv");
    oracle = Columns(table, {"env_steps", "oracle_return"});
    const int c = table.empty() ? -1 : CsvColumn(table[0], "oracle_return");
    double sum = 0;
    int n = 0;
    for (size_t r = table.size(); c >= 0 && r > 1 && n < 10; --r) {
      const Json v = static_cast<size_t>(c) < table[r - 1].size()
                         ? Number(table[r - 1][static_cast<size_t>(c)])
                         : Json(nullptr);
      if (v.is_number()) sum += v.get<double>(), ++n;
    }
    oracle["final_return"] = n > 0 ? Json(sum / n) : Json(nullptr);
  }
  j["oracle"] = oracle;
  const int round = LatestMap(s.run_dir + "/maps");
  Json map = nullptr;
  if (round >= 0) {
    char name[32];
    std::snprintf(name, sizeof(name), "/maps/round_%03d.csv", round);
    const CsvTable table = ReadBounded(s.run_dir + name);
    // a map has as many states as a round asks for (thousands): never thinned
    map = {{"round", round}};
    // a person labelling must not see the oracle's reward of the states they rank
    const bool oracle_shown = s.labeler != "human";
    const std::vector<std::string> names = {"x", "y", "oracle_reward", "learned_reward"};
    for (const std::string& n : names) map[n] = Json::array();
    if (table.size() > 1) {
      std::vector<int> index;
      for (const std::string& n : names) index.push_back(CsvColumn(table[0], n));
      for (size_t r = 1; r < table.size() && r <= 20000; ++r) {
        for (size_t k = 0; k < names.size(); ++k) {
          const int c = names[k] == "oracle_reward" && !oracle_shown ? -1 : index[k];
          map[names[k]].push_back(c >= 0 && static_cast<size_t>(c) < table[r].size()
                                      ? Number(table[r][static_cast<size_t>(c)])
                                      : Json(nullptr));
        }
      }
    }
  }
  j["map"] = map;
  j["nodes"] = Json::parse(nodes.Json(now));
  return j.dump();
}

}  // namespace clrvis::cli
