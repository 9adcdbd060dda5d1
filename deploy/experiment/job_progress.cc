#include "deploy/experiment/job_progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "deploy/experiment/experiment_results.h"

namespace clrvis::cli {
namespace {

// The env_steps (second field) of the last complete line of a CSV file, 0 if none: only the
// file's last 4 KiB are read, however long the run.
int64_t LastEnvSteps(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return 0;
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<size_t>(size - from), '\0');
  if (!in.read(tail.data(), static_cast<std::streamsize>(tail.size()))) return 0;
  // a line being written has no newline yet: the last complete one ends at the last '\n'
  const size_t end = tail.rfind('\n');
  if (end == std::string::npos || end == 0) return 0;
  const size_t begin = tail.rfind('\n', end - 1);
  if (begin == std::string::npos) return 0;  // the header only (or a line over 4 KiB)
  const std::string line = tail.substr(begin + 1, end - begin - 1);
  long long update = 0, steps = 0;
  if (std::sscanf(line.c_str(), "%lld,%lld", &update, &steps) != 2 || steps < 0) return 0;
  return steps;
}

std::string Steps(int64_t n) {
  char text[32];
  if (n >= 1000000) {
    std::snprintf(text, sizeof(text), "%.1fM", static_cast<double>(n) / 1e6);
  } else if (n >= 1000) {
    std::snprintf(text, sizeof(text), "%.0fk", static_cast<double>(n) / 1e3);
  } else {
    std::snprintf(text, sizeof(text), "%lld", static_cast<long long>(n));
  }
  return text;
}

}  // namespace

double JobProgress::fraction() const {
  if (total_env_steps <= 0) return 0;
  return std::clamp(static_cast<double>(env_steps) / static_cast<double>(total_env_steps), 0.0,
                    1.0);
}

std::string JobProgress::Text() const {
  std::string text;
  if (rounds_done >= 0) {
    text = std::to_string(rounds_done) + "/" + std::to_string(rounds) + " rounds, ";
  }
  return text + Steps(env_steps) + "/" + Steps(total_env_steps) + " steps";
}

JobProgress ReadJobProgress(const JobSpec& job, int64_t steps_per_round) {
  JobProgress p;
  p.rounds = job.rounds;
  if (job.method.takes_feedback()) {
    p.rounds_done = static_cast<int>(CsvRows(job.run_dir() + "/metrics.csv"));
  }
  p.total_env_steps = steps_per_round * job.rounds;
  p.env_steps = LastEnvSteps(job.run_dir() + "/curve.csv");
  return p;
}

std::optional<double> SecondsLeft(const std::vector<RunningJob>& running,
                                  const std::vector<ExperimentMethod>& pending,
                                  const std::map<ExperimentMethod, double>& typical_s,
                                  int parallel) {
  // a running job's projected total at its rate since it started here
  auto projected_total = [](const RunningJob& r) -> std::optional<double> {
    const double gained = r.fraction - r.start_fraction;
    if (gained <= 0 || r.ran_s <= 0) return std::nullopt;
    return r.ran_s / gained;  // seconds for the whole job at that rate
  };
  std::map<ExperimentMethod, double> typical = typical_s;
  std::map<ExperimentMethod, std::vector<double>> projected;
  for (const RunningJob& r : running) {
    if (const std::optional<double> t = projected_total(r)) projected[r.method].push_back(*t);
  }
  for (const auto& [method, totals] : projected) {
    if (typical.count(method)) continue;
    double sum = 0;
    for (double t : totals) sum += t;
    typical[method] = sum / static_cast<double>(totals.size());
  }
  double left = 0;
  for (const RunningJob& r : running) {
    if (const std::optional<double> t = projected_total(r)) {
      left += *t * (1 - r.fraction);
    } else if (const auto it = typical.find(r.method); it != typical.end()) {
      left += std::max(0.0, it->second * (1 - r.fraction));  // no progress here yet
    } else {
      return std::nullopt;
    }
  }
  for (const ExperimentMethod& m : pending) {
    const auto it = typical.find(m);
    if (it == typical.end()) return std::nullopt;
    left += it->second;
  }
  if (running.empty() && pending.empty()) return 0.0;
  return std::max(1.0, left / std::max(1, parallel));
}

}  // namespace clrvis::cli
