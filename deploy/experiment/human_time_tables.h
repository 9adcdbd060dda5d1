// The human-time model's table of results/README.md, from a `clrvis human-time` folder
// (deploy/human_time.sh: results/human_time/): the seconds a ranking of M clusters costs on each
// env (its table.csv: mean and s.d. over the rankings) and a comparison on DRLHP's page (its
// compare_table.csv, if it has one). Plain values; the files read back strictly.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis::cli {

// The headers of `clrvis human-time`'s table.csv (a row per env and M) and compare_table.csv (a
// row per env), as written (deploy/cli/cmd_human_time.cc, human_time_compare.cc) and read back.
constexpr const char* kRankingTableHeader =
    "env,ranked_clusters,rankings,mean_s,sd_s,median_s,min_s,max_s";
constexpr const char* kComparisonTableHeader = "env,rounds,pairs_per_round,mean_s,sd_s,min_s,max_s";

// The file of a human-time folder naming the build that made it (JobBuild::ResultsName: commit
// and flavour), one line; `clrvis human-time` writes it, deploy/human_time.sh copies it up
constexpr const char* kHumanTimeBuildFile = "build.txt";

// writes DIR/build.txt for this build
Status WriteHumanTimeBuild(const std::string& dir);

struct HumanTimeData {
  std::string name;   // the folder's name ("human_time")
  std::string build;  // its build.txt, or "" without one
  struct Seconds {
    double mean = 0, sd = 0;
    int n = 0;  // rankings (or comparison rounds) measured
  };
  std::map<std::string, std::map<int, Seconds>> ranking;  // env -> M -> seconds a ranking
  std::map<std::string, Seconds> comparison;              // env -> seconds a comparison
};

// true when `dir` is a human-time folder (a table.csv, no results.csv)
bool IsHumanTimeFolder(const std::string& dir);
// its table.csv and compare_table.csv, every row checked, and build.txt if it has one (a build's
// name, IsBuildName); the error names file, line and field
StatusOr<HumanTimeData> ReadHumanTimeData(const std::string& dir);
// a table.csv alone (env -> M -> seconds a ranking), read as ReadHumanTimeData reads it
StatusOr<std::map<std::string, std::map<int, HumanTimeData::Seconds>>> ReadRankingTable(
    const std::string& path);
// "" without any folder
std::string HumanTimeTable(const std::vector<HumanTimeData>& folders);

}  // namespace clrvis::cli
