#include "deploy/experiment/human_time_tables.h"

#include <cmath>
#include <set>
#include <sstream>

#include "core/build_info.h"
#include "core/files.h"
#include "deploy/experiment/job_folder.h"
#include "deploy/experiment/table_cells.h"
#include "deploy/run/csv_table.h"

namespace clrvis::cli {
namespace {

// the rows of `path` (checked against `header`): env, a whole number in [1, 1e6] (column 1; M
// or rounds), the count (column 2 for rankings, 1 for comparisons), mean and s.d. (columns 3,
// 4), every field of a number a finite number >= 0
Status ReadSeconds(const std::string& path, const char* header, bool by_m, HumanTimeData* out) {
  CLRVIS_ASSIGN_OR_RETURN(const CsvTable table, ReadCsvWithHeader(path, header));
  const size_t fields = table[0].size();
  for (size_t k = 1; k < table.size(); ++k) {
    const std::vector<std::string>& f = table[k];
    if (f.empty()) continue;
    const std::string where = path + ":" + std::to_string(k + 1) + ": ";
    if (f.size() != fields) {
      return InvalidArgument(where + "expected " + std::to_string(fields) + " fields");
    }
    if (f[0].empty() ||
        f[0].find_first_not_of("abcdefghijklmnopqrstuvwxyz_0123456789") != std::string::npos) {
      return InvalidArgument(where + "field 'env': expected a name, got '" + f[0] + "'");
    }
    std::vector<double> v(fields, 0);
    for (size_t c = 1; c < fields; ++c) {
      if (!ParseCsvNumber(f[c], &v[c]) || !std::isfinite(v[c]) || v[c] < 0 ||
          (c < 3 && (v[c] != std::floor(v[c]) || v[c] < 1 || v[c] > 1e6))) {
        return InvalidArgument(where + "field '" + table[0][c] + "': unexpected '" + f[c] + "'");
      }
    }
    const HumanTimeData::Seconds s{v[3], v[4], static_cast<int>(by_m ? v[2] : v[1])};
    if (by_m) {
      if (!out->ranking[f[0]].emplace(static_cast<int>(v[1]), s).second) {
        return InvalidArgument(where + "a second row of " + f[0] + " at M = " + f[1]);
      }
    } else if (!out->comparison.emplace(f[0], s).second) {
      return InvalidArgument(where + "a second row of " + f[0]);
    }
  }
  return Status::Ok();
}

}  // namespace

Status WriteHumanTimeBuild(const std::string& dir) {
  return ReplaceFile(dir + "/" + kHumanTimeBuildFile,
                     JobBuild::Of(ThisBuild()).ResultsName() + "\n");
}

bool IsHumanTimeFolder(const std::string& dir) {
  return PathExists(dir + "/table.csv") && !PathExists(dir + "/results.csv");
}

StatusOr<HumanTimeData> ReadHumanTimeData(const std::string& dir) {
  HumanTimeData h;
  h.name = LastPathPart(dir);
  if (!PathExists(dir + "/table.csv")) {
    return NotFound(dir + "/table.csv: no such file (a human-time folder's rankings)");
  }
  CLRVIS_RETURN_IF_ERROR(ReadSeconds(dir + "/table.csv", kRankingTableHeader, true, &h));
  if (PathExists(dir + "/compare_table.csv")) {
    CLRVIS_RETURN_IF_ERROR(
        ReadSeconds(dir + "/compare_table.csv", kComparisonTableHeader, false, &h));
  }
  const std::string build = dir + "/" + kHumanTimeBuildFile;
  if (PathExists(build)) {
    CLRVIS_ASSIGN_OR_RETURN(std::string text, ReadFileUpTo(build, 4096));
    if (!text.empty() && text.back() == '\n') text.pop_back();
    if (!IsBuildName(text)) {
      return InvalidArgument(build + ": expected one line naming a build (commit and flavour)");
    }
    h.build = text;
  }
  return h;
}

StatusOr<std::map<std::string, std::map<int, HumanTimeData::Seconds>>> ReadRankingTable(
    const std::string& path) {
  HumanTimeData h;
  CLRVIS_RETURN_IF_ERROR(ReadSeconds(path, kRankingTableHeader, true, &h));
  return h.ranking;
}

std::string HumanTimeTable(const std::vector<HumanTimeData>& folders) {
  std::ostringstream r;
  for (const HumanTimeData& h : folders) {
    std::set<int> ms;
    for (const auto& [env, by_m] : h.ranking) {
      for (const auto& [m, s] : by_m) ms.insert(m);
    }
    r << "\n| " << h.name << ": env |";
    for (int m : ms) r << " M = " << m << " |";
    if (!h.comparison.empty()) r << " a comparison |";
    r << "\n|---|";
    for (size_t k = 0; k < ms.size() + (h.comparison.empty() ? 0 : 1); ++k) r << "---|";
    r << "\n";
    for (const auto& [env, by_m] : h.ranking) {
      r << "| " << env << " |";
      for (int m : ms) {
        const auto at = by_m.find(m);
        r << " "
          << (at == by_m.end()
                  ? std::string("-")
                  : Format("%.1f", at->second.mean) + " ± " + Format("%.1f", at->second.sd))
          << " |";
      }
      if (!h.comparison.empty()) {
        const auto at = h.comparison.find(env);
        r << " "
          << (at == h.comparison.end()
                  ? std::string("-")
                  : Format("%.2f", at->second.mean) + " ± " + Format("%.2f", at->second.sd))
          << " |";
      }
      r << "\n";
    }
  }
  const std::string rows = r.str();
  return rows.empty() ? ""
                      : "### The human-time model: the seconds of a ranking of M clusters, and of "
                        "a comparison\n\nMean ± s.d. over the rankings the scripted person made "
                        "in the labeling page (and over the rounds of comparisons in DRLHP's "
                        "page), by the model's operator times.\n" +
                            rows + "\n";
}

}  // namespace clrvis::cli
