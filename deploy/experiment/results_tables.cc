#include "deploy/experiment/results_tables.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/files.h"
#include "deploy/experiment/method_comparison.h"
#include "deploy/run/csv_table.h"

namespace clrvis::cli {
namespace {

constexpr const char* kResultsHeader =
    "method,env,seed,round,human_seconds,env_steps,oracle_return,heldout_agreement,"
    "heldout_agreement_top";
constexpr const char* kBegin = "<!-- clrvis tables:";
constexpr const char* kEnd = "<!-- /clrvis tables -->";

bool ParseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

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

std::string MeanSe(const std::vector<double>& x) {
  const Describe d = DescribeSample(x);
  return Format("%.3f", d.mean) + " ± " + Format("%.3f", d.se);
}

std::string H1Table(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "| experiment | seeds | clrvis final | drlhp final | clrvis - drlhp over the grid, paired "
       "[95%] | paired p | Welch p | Cohen's d [95%] | H1 at 95% (unpaired / paired) |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const ExperimentData& e : experiments) {
    const MethodComparison c =
        CompareAtEqualTime(e.rows, ExperimentMethod::Clrvis(), ExperimentMethod::Drlhp());
    if (!c.comparable()) continue;
    any = true;
    r << "| " << e.name << " | " << c.paired_seeds << " | " << MeanSe(c.finals[0]) << " | "
      << MeanSe(c.finals[1]) << " | " << Interval(c.paired_diff, "%.3f") << " | "
      << (c.paired.valid ? Format("%.4f", c.paired.p_greater) : "-") << " | "
      << (c.welch.valid ? Format("%.4f", c.welch.p_greater) : "-") << " | "
      << Interval(c.effect, "%.2f") << " | " << (c.holds() ? "holds" : "does not hold") << " / "
      << (c.paired_holds() ? "holds" : "does not hold") << " |\n";
  }
  return any ? "### H1: CLRVis against DRLHP at equal human time\n\n" + r.str() : "";
}

std::string SpeedUpTable(const std::vector<ExperimentData>& experiments) {
  using Kind = ExperimentMethod::Kind;
  std::ostringstream r;
  r << "| experiment | target | return | first DRLHP there | its seconds | clrvis seconds | "
       "speed-up |\n|---|---|---|---|---|---|---|\n";
  bool any = false;
  auto seconds = [](const Reach& reach) {
    if (std::isnan(reach.seconds)) return std::string("never");
    return (reach.first_round ? "<= " : "") + std::to_string(std::lround(reach.seconds));
  };
  for (const ExperimentData& e : experiments) {
    const Summary summary = Summarise(e.rows);
    ExperimentMethod best_drlhp, best_clrvis;
    const double best = BestMean(summary, Kind::kDrlhp, &best_drlhp);
    // the speed-up is CLRVis's at the config's M (a break-even sweep has none)
    if (!std::isfinite(best) || summary.count(ExperimentMethod::Clrvis()) == 0) continue;
    any = true;
    auto row = [&](const std::string& target, double value) {
      const SpeedUp s = SpeedUpAt(summary, value);
      r << "| " << e.name << " | " << target << " | " << Format("%.4g", value) << " | "
        << (std::isnan(s.other.seconds) ? "-" : s.drlhp.Name()) << " | " << seconds(s.other)
        << " | " << seconds(s.clrvis) << " | "
        << (s.valid ? s.bound + Format("%.2f", s.ratio) + "x" : "-") << " |\n";
      return s;
    };
    const SpeedUp s = row("DRLHP's best (" + best_drlhp.Name() + ")", best);
    if (std::isnan(s.clrvis.seconds)) {
      row("CLRVis's best", BestMean(summary, Kind::kClrvis, &best_clrvis));
    }
  }
  return any ? "\n### Human seconds to a return, and the speed-up (DRLHP's seconds / "
               "CLRVis's)\n\n" +
                   r.str()
             : "";
}

std::string LabelledComparisons(const std::vector<ExperimentData>& experiments,
                                const std::string& title, const std::string& verdict,
                                std::vector<MethodComparison> (*of)(const std::vector<Row>&,
                                                                    const Summary&)) {
  std::vector<MethodComparison> all;
  std::vector<std::string> labels;
  for (const ExperimentData& e : experiments) {
    for (MethodComparison& c : of(e.rows, Summarise(e.rows))) {
      if (!c.comparable()) continue;
      all.push_back(std::move(c));
      labels.push_back(e.name);
    }
  }
  if (all.empty()) return "";
  return "\n### " + title + "\n\n" + ComparisonTable(all, verdict, "experiment", labels);
}

std::string BreakEvenTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "| experiment | M | seeds | clrvis final | modelled seconds of a ranking | break-even "
       "seconds [95%] | P(modelled < break-even) |\n|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const ExperimentData& e : experiments) {
    if (e.break_even.size() < 2) continue;
    const auto& header = e.break_even[0];
    auto at = [&header](const std::vector<std::string>& row, const char* name) {
      const int c = CsvColumn(header, name);
      return c >= 0 && static_cast<size_t>(c) < row.size() ? row[static_cast<size_t>(c)]
                                                           : std::string("?");
    };
    auto bounded = [&](const std::vector<std::string>& row, const char* value, const char* bound) {
      const std::string b = at(row, bound);
      return (b == "at_most" ? "<= " : b == "above" ? "> " : "") + at(row, value);
    };
    for (size_t k = 1; k < e.break_even.size(); ++k) {
      const auto& row = e.break_even[k];
      if (row.empty()) continue;
      any = true;
      r << "| " << e.name << " | " << at(row, "ranked_clusters") << " | " << at(row, "seeds")
        << " | " << at(row, "clrvis_final_mean") << " ± " << at(row, "clrvis_final_se") << " | "
        << at(row, "modelled_seconds") << " | "
        << bounded(row, "break_even_seconds", "break_even_bound") << " ["
        << bounded(row, "low_seconds", "low_bound") << ", "
        << bounded(row, "high_seconds", "high_bound") << "] | " << at(row, "p_modelled_below")
        << " |\n";
    }
  }
  return any ? "\n### The break-even human time of a ranking\n\n" + r.str() : "";
}

std::string FinalReturnsTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "\n### Every method's final return\n\n"
       "| experiment | method | seeds | rounds | human seconds | env steps | final oracle return "
       "(mean ± s.e.) |\n|---|---|---|---|---|---|---|\n";
  for (const ExperimentData& e : experiments) {
    for (const auto& [method, points] : Summarise(e.rows)) {
      if (points.empty()) continue;
      const Point& last = points.rbegin()->second;
      const bool oracle = !method.takes_feedback();
      const size_t rounds = points.size() - points.count(kBeforeFeedback);
      r << "| " << e.name << " | " << method.Name() << " | " << last.n << " | "
        << (oracle ? "-" : std::to_string(rounds)) << " | "
        << (oracle ? "-" : std::to_string(std::lround(last.human_seconds))) << " | "
        << Format("%.0f", last.env_steps) << " | " << Format("%.3f", last.mean) << " ± "
        << Format("%.3f", last.se) << " |\n";
    }
  }
  return r.str();
}

}  // namespace

StatusOr<ExperimentData> ReadExperimentData(const std::string& dir) {
  const std::string path = dir + "/results.csv";
  if (!PathExists(path)) return NotFound(path + ": no such file (an experiment's results)");
  const CsvTable table = ReadCsv(path);
  if (table.empty()) return InvalidArgument(path + ": empty");
  std::string header;
  for (const std::string& f : table[0]) header += (header.empty() ? "" : ",") + f;
  if (header != kResultsHeader) {
    return InvalidArgument(path + ":1: expected the header " + std::string(kResultsHeader));
  }
  ExperimentData e;
  const size_t slash = dir.find_last_not_of('/');
  const std::string trimmed = dir.substr(0, slash + 1);
  e.name = trimmed.substr(trimmed.find_last_of('/') + 1);
  for (size_t k = 1; k < table.size(); ++k) {
    const std::vector<std::string>& f = table[k];
    const std::string where = path + ":" + std::to_string(k + 1) + ": ";
    if (f.size() != 9) return InvalidArgument(where + "expected 9 fields");
    auto method = ExperimentMethod::Parse(f[0]);
    if (!method.ok())
      return InvalidArgument(where + "field 'method': " + method.status().message());
    if (e.env.empty()) e.env = f[1];
    if (f[1] != e.env) return InvalidArgument(where + "field 'env': another env than " + e.env);
    double v[7];
    const char* names[] = {"seed",
                           "round",
                           "human_seconds",
                           "env_steps",
                           "oracle_return",
                           "heldout_agreement",
                           "heldout_agreement_top"};
    for (int i = 0; i < 7; ++i) {
      if (!ParseNumber(f[static_cast<size_t>(i) + 2], &v[i]) || (i < 4 && !std::isfinite(v[i]))) {
        return InvalidArgument(where + "field '" + names[i] + "': expected a number, got '" +
                               f[static_cast<size_t>(i) + 2] + "'");
      }
    }
    if (v[0] != std::floor(v[0]) || v[0] < 0 || v[0] > 1e6 || v[1] != std::floor(v[1]) ||
        v[1] < kBeforeFeedback || v[1] > 1e9) {
      return InvalidArgument(where + "fields 'seed', 'round': expected whole numbers");
    }
    Row row;
    row.method = *method;
    row.seed = static_cast<int>(v[0]);
    row.round = static_cast<int>(v[1]);
    row.human_seconds = v[2];
    row.env_steps = v[3];
    row.oracle_return = v[4];
    row.heldout_agreement = v[5];
    row.heldout_agreement_top = v[6];
    e.rows.push_back(row);
  }
  if (PathExists(dir + "/break_even.csv")) e.break_even = ReadCsv(dir + "/break_even.csv");
  return e;
}

std::string ResultsTables(const std::vector<ExperimentData>& experiments) {
  std::string folders;
  for (const ExperimentData& e : experiments) folders += (folders.empty() ? "" : ", ") + e.name;
  return "Made by `clrvis tables` from the results.csv (and break_even.csv) of " + folders +
         "; do not edit by hand. Intervals: 95% percentile bootstrap over seeds (paired: each "
         "seed with both its runs); p: one-sided (a > b).\n\n" +
         H1Table(experiments) + SpeedUpTable(experiments) +
         LabelledComparisons(experiments,
                             "The paper's design choices: CLRVis against each ablation",
                             "the choice helps", AblationComparisons) +
         LabelledComparisons(experiments, "H1 as the simulated human errs", "H1 holds (paired)",
                             NoiseComparisons) +
         BreakEvenTable(experiments) + FinalReturnsTable(experiments);
}

namespace {

// where the block begins (the first marker's line) and ends (after the second marker)
Status FindBlock(const std::string& readme, size_t* begin, size_t* begin_end, size_t* end) {
  *begin = readme.find(kBegin);
  if (*begin == std::string::npos) {
    return InvalidArgument(std::string("no '") + kBegin + " FOLDER... -->' marker");
  }
  if (readme.find(kBegin, *begin + 1) != std::string::npos) {
    return InvalidArgument(std::string("more than one '") + kBegin + "' marker");
  }
  *begin_end = readme.find("-->", *begin);
  *end = readme.find(kEnd);
  if (*begin_end == std::string::npos || *end == std::string::npos || *end < *begin_end ||
      readme.find(kEnd, *end + 1) != std::string::npos) {
    return InvalidArgument(std::string("expected one '") + kEnd + "' after the '" + kBegin +
                           "' marker");
  }
  *begin_end += 3;
  return Status::Ok();
}

}  // namespace

StatusOr<std::vector<std::string>> TablesFolders(const std::string& readme) {
  size_t begin = 0, begin_end = 0, end = 0;
  CLRVIS_RETURN_IF_ERROR(FindBlock(readme, &begin, &begin_end, &end));
  const size_t from = begin + std::string(kBegin).size();
  std::istringstream words(readme.substr(from, begin_end - 3 - from));
  std::vector<std::string> folders;
  for (std::string w; words >> w;) {
    if (w.find("..") != std::string::npos || w[0] == '/') {
      return InvalidArgument("the folder '" + w + "' is not one beside the README");
    }
    folders.push_back(w);
  }
  if (folders.empty()) return InvalidArgument(std::string("the '") + kBegin + "' names no folder");
  return folders;
}

StatusOr<std::string> ReplaceTablesBlock(const std::string& readme, const std::string& tables) {
  size_t begin = 0, begin_end = 0, end = 0;
  CLRVIS_RETURN_IF_ERROR(FindBlock(readme, &begin, &begin_end, &end));
  return readme.substr(0, begin_end) + "\n\n" + tables + "\n" + readme.substr(end);
}

}  // namespace clrvis::cli
