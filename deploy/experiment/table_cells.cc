#include "deploy/experiment/table_cells.h"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace clrvis::cli {

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// "v [lo, hi]" of an interval, "-" without one
std::string Interval(const BootstrapInterval& i, const char* format) {
  if (!i.valid) return "-";
  return Format(format, i.estimate) + " [" + Format(format, i.low) + ", " + Format(format, i.high) +
         "]";
}

std::string MeanSeCell(const std::vector<double>& x, const char* format) {
  const Describe d = DescribeSample(x);
  return Format(format, d.mean) + " ± " + Format(format, d.se);
}

// "mean ± s.e." of a round's point, the s.e. to two significant digits (whole above 100)
std::string PointCell(const Point& p) {
  return Format("%.4g", p.mean) + " ± " +
         (p.se >= 100 ? Format("%.0f", p.se) : Format("%.2g", p.se));
}

std::string SignedRankCells(const SignedRankTest& w, size_t seeds) {
  if (!w.valid) return "- | -";
  return std::to_string(w.ahead) + " of " + std::to_string(seeds) + " | " +
         Format("%.4f", w.p_greater);
}

BootstrapInterval PairedChange(const PairedValues& c) {
  std::vector<std::vector<double>> at, from;  // by seed, one point each
  for (size_t k = 0; k < c.at.size(); ++k) {
    at.push_back({c.at[k]});
    from.push_back({c.from[k]});
  }
  return PairedBootstrapMeanDifference(at, from);
}

std::string PairedCells(const PairedValues& c, const BootstrapInterval& change, const char* format,
                        int direction) {
  std::string cells = MeanSeCell(c.at, format) + " | " + Interval(change, format);
  if (direction == 0) return cells;
  const TTest test = direction > 0 ? PairedTTest(c.at, c.from) : PairedTTest(c.from, c.at);
  return cells + " | " + (test.valid ? Format("%.4f", test.p_greater) : "-");
}

std::string PairedCells(const PairedValues& c, const char* format, int direction) {
  return PairedCells(c, PairedChange(c), format, direction);
}

bool FirstTime(std::vector<Runs>* seen, Runs runs) {
  if (std::find(seen->begin(), seen->end(), runs) != seen->end()) return false;
  seen->push_back(std::move(runs));
  return true;
}

}  // namespace clrvis::cli
