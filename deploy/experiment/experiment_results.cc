#include "deploy/experiment/experiment_results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/files.h"
#include "deploy/run/csv_table.h"

namespace clrvis::cli {
namespace {

using Table = CsvTable;
int Column(const std::vector<std::string>& header, const std::string& name) {
  return CsvColumn(header, name);
}

// The oracle's rows: one per update of its curve.csv, thinned to at most 200 points.
std::vector<Row> OracleRows(const JobSpec& job, const Table& rows) {
  std::vector<Row> out;
  if (rows.size() < 2) return out;
  const int steps = Column(rows[0], "env_steps"), ret = Column(rows[0], "oracle_return");
  const size_t every = std::max<size_t>(1, (rows.size() - 1) / 200);
  for (size_t k = 1; k < rows.size(); ++k) {
    if (k % every != 0 && k + 1 != rows.size()) continue;
    Row r;
    r.method = job.method;
    r.seed = job.seed;
    r.round = static_cast<int>(k);
    r.env_steps = std::stod(rows[k].at(steps));
    r.oracle_return = std::stod(rows[k].at(ret));
    out.push_back(r);
  }
  return out;
}

// A feedback method's rows: one per round of its metrics.csv.
std::vector<Row> RunRows(const JobSpec& job, const Table& rows) {
  std::vector<Row> out;
  if (rows.size() < 2) return out;
  const std::vector<std::string>& h = rows[0];
  const int round = Column(h, "round"), human = Column(h, "human_seconds"),
            steps = Column(h, "env_steps"), ret = Column(h, "oracle_return");
  const int agree = Column(h, "heldout_agreement"), agree_top = Column(h, "heldout_agreement_top");
  auto optional = [](const std::vector<std::string>& row, int column) {
    return column >= 0 && column < static_cast<int>(row.size()) ? std::stod(row[column]) : NAN;
  };
  for (size_t k = 1; k < rows.size(); ++k) {
    Row r;
    r.method = job.method;
    r.seed = job.seed;
    r.round = std::stoi(rows[k].at(round));
    r.human_seconds = std::stod(rows[k].at(human));
    r.env_steps = std::stod(rows[k].at(steps));
    r.oracle_return = std::stod(rows[k].at(ret));
    r.heldout_agreement = optional(rows[k], agree);
    r.heldout_agreement_top = optional(rows[k], agree_top);
    out.push_back(r);
  }
  return out;
}

}  // namespace

std::vector<Row> ReadJobRows(const JobSpec& job) {
  try {
    if (!job.method.takes_feedback()) return OracleRows(job, ReadCsv(job.run_dir() + "/curve.csv"));
    std::vector<Row> rows = RunRows(job, ReadCsv(job.run_dir() + "/metrics.csv"));
    const Table curve = ReadCsv(job.run_dir() + "/curve.csv");
    if (!rows.empty() && curve.size() >= 2) {  // x = 0: the first rollout's return
      Row initial;
      initial.method = job.method;
      initial.seed = job.seed;
      initial.round = kBeforeFeedback;
      initial.oracle_return = std::stod(curve[1].at(Column(curve[0], "oracle_return")));
      rows.insert(rows.begin(), initial);
    }
    return rows;
  } catch (const std::exception& e) {  // a field that is not a number, or a missing column
    std::fprintf(stderr, "experiment: %s: a malformed CSV row (%s); its rows are left out\n",
                 job.name.c_str(), e.what());
    return {};
  }
}

size_t CsvRows(const std::string& path) {
  const size_t lines = ReadCsv(path).size();
  return lines > 0 ? lines - 1 : 0;
}

Status WriteResults(const std::string& dir, const std::string& env, const std::vector<Row>& rows) {
  std::string csv = std::string(kResultsCsvHeader) + "\n";
  char line[256];
  for (const Row& r : rows) {
    std::snprintf(line, sizeof(line), "%s,%s,%d,%d,%.3f,%.0f,%.6g,%.4f,%.4f\n",
                  r.method.Name().c_str(), env.c_str(), r.seed, r.round, r.human_seconds,
                  r.env_steps, r.oracle_return, r.heldout_agreement, r.heldout_agreement_top);
    csv += line;
  }
  return ReplaceFile(dir + "/results.csv", csv);
}

Status WriteSummary(const std::string& dir, const Summary& summary) {
  std::string csv =
      "method,round,human_seconds,env_steps,oracle_return_mean,oracle_return_se,seeds\n";
  char line[256];
  for (const auto& [method, points] : summary) {
    for (const auto& [round, p] : points) {
      std::snprintf(line, sizeof(line), "%s,%d,%.3f,%.0f,%.6g,%.6g,%d\n", method.Name().c_str(),
                    round, p.human_seconds, p.env_steps, p.mean, p.se, p.n);
      csv += line;
    }
  }
  return ReplaceFile(dir + "/summary.csv", csv);
}

Status WriteFigureInputs(const std::string& dir, const std::vector<Row>& rows,
                         const Summary& summary, bool from_zero) {
  // the oracle's final mean return across the human-seconds axis, from x = 0 (or, for a log
  // axis, the first feedback point) to the last
  double x0 = INFINITY, x1 = 0, y = NAN;
  std::string methods;
  for (const auto& [method, points] : summary) {
    if (!method.takes_feedback()) {
      if (!points.empty()) y = points.rbegin()->second.mean;
      continue;
    }
    methods += (methods.empty() ? "" : " ") + method.Name();
    for (const auto& [round, p] : points) {
      if (round == kBeforeFeedback) continue;  // x = 0
      x0 = std::min(x0, p.human_seconds);
      x1 = std::max(x1, p.human_seconds);
    }
  }
  if (!std::isfinite(x0) || from_zero) x0 = 0;
  std::ostringstream line;
  line << x0 << "," << y << "\n" << x1 << "," << y << "\n";
  // every seed's curve, for the figures' thin lines (the header a gnuplot comment): a blank line
  // ends a run (gnuplot draws each block as its own line), runs in the methods' order, then by
  // seed, rounds in order
  std::map<std::pair<ExperimentMethod, int>, std::map<int, const Row*>> runs;
  for (const Row& r : rows) runs[{r.method, r.seed}][r.round] = &r;
  std::string seeds = "# method,seed,round,human_seconds,env_steps,oracle_return\n";
  char text[256];
  for (const auto& [run, points] : runs) {
    for (const auto& [round, r] : points) {
      std::snprintf(text, sizeof(text), "%s,%d,%d,%.3f,%.0f,%.6g\n", r->method.Name().c_str(),
                    r->seed, round, r->human_seconds, r->env_steps, r->oracle_return);
      seeds += text;
    }
    seeds += "\n";
  }
  for (const Status& s : {ReplaceFile(dir + "/oracle_line.csv", line.str()),
                          ReplaceFile(dir + "/methods.txt", methods + "\n"),
                          ReplaceFile(dir + "/seeds.csv", seeds)}) {
    CLRVIS_RETURN_IF_ERROR(s);
  }
  return Status::Ok();
}

}  // namespace clrvis::cli
