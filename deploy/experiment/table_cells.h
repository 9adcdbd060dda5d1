// The cells of results/README.md's tables (results_tables.h, map_tables.h): numbers, intervals,
// "mean ± s.e.", a paired change with its interval and test, and which folders' runs a table
// has shown already. Pure functions.
#pragma once

#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include "deploy/experiment/experiment_data.h"
#include "deploy/experiment/experiment_report.h"
#include "deploy/experiment/experiment_stats.h"

namespace clrvis::cli {

std::string Format(const char* format, double value);
// "v [lo, hi]" of an interval, "-" without one
std::string Interval(const BootstrapInterval& i, const char* format);
std::string MeanSeCell(const std::vector<double>& x, const char* format);
// "mean ± s.e." of a round's point, the s.e. to two significant digits (whole above 100)
std::string PointCell(const Point& p);

// "A of N | p": the seeds (of N paired) whose a ends above b, and the signed-rank test's
// one-sided p; "- | -" without a test
std::string SignedRankCells(const SignedRankTest& w, size_t seeds);

// Values of the same seeds, paired: `at` (a round, or a variant) against `from` (round 0, or
// full CLRVis).
struct PairedValues {
  std::vector<double> at, from;  // by seed
};

// at - from, paired over the seeds: its percentile bootstrap interval
BootstrapInterval PairedChange(const PairedValues& c);
// "mean ± s.e. of at | at - from, paired [95%]" and, with a direction, " | the one-sided paired
// p" that `at` is above `from` (rises, +1) or below it (falls, -1); `change`: PairedChange(c)
std::string PairedCells(const PairedValues& c, const BootstrapInterval& change, const char* format,
                        int direction);
std::string PairedCells(const PairedValues& c, const char* format, int direction);

// The runs of `e`'s methods that `of` selects, as (method, seed, round, return): two folders
// with the same runs (one's linked into the other, as reproduce.sh reuses finished jobs) give
// the same rows, which a table shows once.
using Runs = std::vector<std::tuple<std::string, int, int, double>>;
template <typename Selected>
Runs RunsOf(const ExperimentData& e, Selected of) {
  Runs runs;
  for (const Row& r : e.rows) {
    if (of(r.method)) runs.emplace_back(r.method.Name(), r.seed, r.round, r.oracle_return);
  }
  std::sort(runs.begin(), runs.end());
  return runs;
}

// true the first time `runs` is seen
bool FirstTime(std::vector<Runs>* seen, Runs runs);

}  // namespace clrvis::cli
