#include "deploy/experiment/break_even_tables.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "deploy/experiment/table_cells.h"
#include "deploy/run/csv_table.h"

namespace clrvis::cli {
namespace {

// a field of a break_even.csv row by its column's name ("?" past the row's end: the rows are
// checked when read, ReadExperimentData)
std::string At(const ExperimentData& e, const std::vector<std::string>& row, const char* name) {
  const int c = CsvColumn(e.break_even[0], name);
  return c >= 0 && static_cast<size_t>(c) < row.size() ? row[static_cast<size_t>(c)]
                                                       : std::string("?");
}

// the seeds of a break-even folder's CLRVis runs, "seeds 100-102" (or "seeds 0, 2, 5")
std::string SeedsLabel(const std::set<int>& seeds) {
  if (seeds.empty()) return "no seeds";
  const bool contiguous = *seeds.rbegin() - *seeds.begin() + 1 == static_cast<int>(seeds.size());
  if (contiguous) {
    return seeds.size() == 1
               ? "seed " + std::to_string(*seeds.begin())
               : "seeds " + std::to_string(*seeds.begin()) + "-" + std::to_string(*seeds.rbegin());
  }
  std::string label = "seeds ";
  for (int s : seeds) label += (label.size() > 6 ? ", " : "") + std::to_string(s);
  return label;
}

}  // namespace

std::string BreakEvenTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "| experiment | M | seeds | clrvis final | modelled seconds of a ranking | break-even "
       "seconds [95%] | P(modelled < break-even) |\n|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const ExperimentData& e : experiments) {
    if (e.break_even.size() < 2) continue;
    auto bounded = [&](const std::vector<std::string>& row, const char* value, const char* bound) {
      const std::string b = At(e, row, bound);
      return (b == "at_most" ? "<= " : b == "above" ? "> " : "") + At(e, row, value);
    };
    for (size_t k = 1; k < e.break_even.size(); ++k) {
      const auto& row = e.break_even[k];
      if (row.empty()) continue;
      any = true;
      r << "| " << e.name << " | " << At(e, row, "ranked_clusters") << " | " << At(e, row, "seeds")
        << " | " << At(e, row, "clrvis_final_mean") << " ± " << At(e, row, "clrvis_final_se")
        << " | " << At(e, row, "modelled_seconds") << " | "
        << bounded(row, "break_even_seconds", "break_even_bound") << " ["
        << bounded(row, "low_seconds", "low_bound") << ", "
        << bounded(row, "high_seconds", "high_bound") << "] | " << At(e, row, "p_modelled_below")
        << " |\n";
    }
  }
  return any ? "\n### The break-even human time of a ranking\n\n" + r.str() : "";
}

// DRLHP's final return at each budget B of comparisons a round, a row per break-even folder
std::string DrlhpBudgetsTable(const std::vector<ExperimentData>& experiments) {
  std::map<int, double> budgets;  // B -> its seconds a round (the first folder's)
  std::vector<std::pair<std::string, std::map<int, Point>>> rows;
  std::vector<Runs> seen;
  for (const ExperimentData& e : experiments) {
    auto budget = [](const ExperimentMethod& m) { return m.drlhp_per_round > 0; };
    if (e.break_even.size() < 2 || !FirstTime(&seen, RunsOf(e, budget))) continue;
    std::map<int, Point> finals;
    for (const auto& [method, points] : Summarise(e.rows)) {
      if (!budget(method) || points.empty()) continue;
      finals[method.drlhp_per_round] = points.rbegin()->second;
      const auto first = points.find(0);  // its first round: the seconds of every round
      if (first != points.end())
        budgets.emplace(method.drlhp_per_round, first->second.human_seconds);
    }
    if (!finals.empty()) rows.emplace_back(e.name, finals);
  }
  if (rows.empty()) return "";
  std::ostringstream r;
  r << "\n### DRLHP's final return at B comparisons a round\n\nMean ± s.e. over seeds; the "
       "columns: B (its human seconds a round).\n\n| experiment |";
  for (const auto& [b, seconds] : budgets) r << " " << b << " (" << std::lround(seconds) << ") |";
  r << "\n|---|";
  for (size_t k = 0; k < budgets.size(); ++k) r << "---|";
  r << "\n";
  for (const auto& [name, finals] : rows) {
    r << "| " << name << " |";
    for (const auto& [b, seconds] : budgets) {
      const auto at = finals.find(b);
      r << " " << (at == finals.end() ? "-" : PointCell(at->second)) << " |";
    }
    r << "\n";
  }
  return r.str();
}

// The rule of docs/experiment.md: by the seeds the folders ran, P(modelled < break-even) of each
// M summed over the folders; the largest sum chooses M, a tie the smaller M.
std::string MRuleTable(const std::vector<ExperimentData>& experiments) {
  struct Group {
    std::vector<std::string> folders;
    std::map<int, std::map<std::string, double>> p;  // M -> folder -> P
  };
  std::map<std::set<int>, Group> groups;
  for (const ExperimentData& e : experiments) {
    if (e.break_even.size() < 2) continue;
    std::set<int> seeds;
    for (const Row& row : e.rows) {
      if (row.method.kind == ExperimentMethod::Kind::kClrvis && row.method.ranked_clusters > 0) {
        seeds.insert(row.seed);
      }
    }
    Group& g = groups[seeds];
    g.folders.push_back(e.name);
    for (size_t k = 1; k < e.break_even.size(); ++k) {
      const auto& row = e.break_even[k];
      if (row.empty()) continue;
      g.p[std::atoi(At(e, row, "ranked_clusters").c_str())][e.name] =
          std::strtod(At(e, row, "p_modelled_below").c_str(), nullptr);
    }
  }
  if (groups.empty()) return "";
  std::ostringstream r;
  r << "\n### M by the rule of docs/experiment.md\n\nP(modelled < break-even) of each M, summed "
       "over the folders that ran the same seeds; the largest sum chooses M (a tie: the "
       "smaller M).\n";
  for (const auto& [seeds, g] : groups) {
    r << "\n| " << SeedsLabel(seeds) << ": M |";
    for (const std::string& f : g.folders) r << " " << f << " |";
    r << " sum | |\n|---|";
    for (size_t k = 0; k <= g.folders.size(); ++k) r << "---|";
    r << "---|\n";
    int chosen = 0;
    double best = -1;
    std::map<int, double> sums;
    for (const auto& [m, by_folder] : g.p) {
      double sum = 0;
      bool complete = true;
      for (const std::string& f : g.folders) {
        const auto at = by_folder.find(f);
        complete = complete && at != by_folder.end();
        if (at != by_folder.end()) sum += at->second;
      }
      if (!complete) continue;  // an M not swept in every folder is not a candidate
      sums[m] = sum;
      if (sum > best) best = sum, chosen = m;  // ascending M: a tie keeps the smaller
    }
    for (const auto& [m, by_folder] : g.p) {
      r << "| " << m << " |";
      for (const std::string& f : g.folders) {
        const auto at = by_folder.find(f);
        r << " " << (at == by_folder.end() ? "-" : Format("%.3f", at->second)) << " |";
      }
      const auto sum = sums.find(m);
      r << " " << (sum == sums.end() ? "-" : Format("%.3f", sum->second)) << " | "
        << (m == chosen ? "**chosen**" : "") << " |\n";
    }
  }
  return r.str();
}

}  // namespace clrvis::cli
