#include "deploy/cli/experiment_outputs.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/experiment/break_even.h"
#include "deploy/experiment/experiment_maps.h"
#include "deploy/experiment/experiment_report.h"
#include "deploy/experiment/experiment_results.h"
#include "deploy/experiment/job_folder.h"
#include "deploy/shipped_files.h"

namespace clrvis::cli {
namespace {

// The shipped gnuplot script `name` (compiled in: deploy/shipped_files.h) written into `dir`,
// beside the figures it draws (so they can be drawn again by hand); "" if it cannot be written.
std::string FigureScript(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
  if (Status s = ReplaceFile(path, ShippedFile(name)); !s.ok()) {
    std::fprintf(stderr, "experiment: %s\n", s.ToString().c_str());
    return "";
  }
  return path;
}

// The figures: return against human seconds and against env steps, and the t-SNE progression
// of the first CLRVis seed (its first, middle and last round's map).
void DrawFigures(const ExperimentPlanOptions& plan, const std::string& env,
                 const JobSpec& first_clrvis, const std::map<int, MapGapPoint>& gaps) {
  std::ifstream methods_file(plan.out + "/methods.txt");
  std::string methods;
  std::getline(methods_file, methods);
  std::string maps, map_rounds, map_gaps;
  for (int round : std::set<int>{0, first_clrvis.rounds / 2, first_clrvis.rounds - 1}) {
    char name[32];
    std::snprintf(name, sizeof(name), "/maps/round_%03d.csv", round);
    const std::string map = first_clrvis.run_dir() + name;
    if (!PathExists(map)) continue;
    maps += (maps.empty() ? "" : " ") + map;
    map_rounds += (map_rounds.empty() ? "" : " ") + std::to_string(round);
    char gap[32];
    const auto it = gaps.find(round);
    std::snprintf(gap, sizeof(gap), "%.2f",
                  it == gaps.end() ? std::nan("") : it->second.first_seed_ratio);
    map_gaps += (map_gaps.empty() ? "" : " ") + std::string(gap);
  }
  const std::string script = FigureScript(plan.out, "plot_experiment.gp");
  if (script.empty()) return;
  const bool oracle = RunsOracle(plan);
  const std::string cmd = "gnuplot -e \"dir='" + plan.out + "'; env='" + env + "'; mode='" +
                          ExperimentModeName(plan.mode) + "'; oracle='" + (oracle ? "1" : "0") +
                          "'; methods='" + methods + "'; maps='" + maps + "'; maprounds='" +
                          map_rounds + "'; mapgaps='" + map_gaps + "'\" '" + script + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "experiment: the figures failed (%s)\n", cmd.c_str());
  }
}

// The break-even figure (deploy/plot_break_even.gp) from break_even.csv and drlhp_budgets.csv.
void DrawBreakEven(const std::string& dir, const std::string& env) {
  const std::string script = FigureScript(dir, "plot_break_even.gp");
  if (script.empty()) return;
  const std::string cmd = "gnuplot -e \"dir='" + dir + "'; env='" + env + "'\" '" + script + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "experiment: the break-even figure failed (%s)\n", cmd.c_str());
  }
}

// jobs.csv: each finished job's seconds and the host that ran it
Status WriteJobTimes(const std::string& out, const std::vector<JobSpec>& jobs) {
  std::string csv = std::string(kJobsCsvHeader) + "\n";
  for (const JobSpec& j : jobs) {
    CLRVIS_ASSIGN_OR_RETURN(const std::optional<JobDone> done, ReadDone(j));
    if (!done) continue;
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%.0f", done->seconds);
    csv += j.name + "," + j.method.Name() + "," + std::to_string(j.seed) + "," + done->host + "," +
           seconds + "\n";
  }
  return ReplaceFile(out + "/jobs.csv", csv);
}

}  // namespace

Status WriteExperimentOutputs(const ExperimentOutputs& e) {
  const ExperimentPlanOptions& plan = e.plan;
  const std::string& env = e.base.env.name;
  std::vector<Row> rows;
  for (const JobSpec& j : e.jobs) {
    if (!j.finished()) continue;
    const std::vector<Row> r = ReadJobRows(j);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  const Summary summary = Summarise(rows);
  const std::vector<MapRow> maps = ReadMapRows(e.jobs);
  for (const Status& s : {WriteResults(plan.out, env, rows), WriteSummary(plan.out, summary),
                          WriteMaps(plan.out, env, maps),
                          WriteFigureInputs(plan.out, rows, summary,
                                            /*from_zero=*/plan.mode != ExperimentMode::kLong),
                          WriteJobTimes(plan.out, e.jobs)}) {
    CLRVIS_RETURN_IF_ERROR(s);
  }
  ReportInfo info{env, plan.mode, plan.seeds, e.plan_digest, e.build.ResultsName(), "", {}};
  // the CLRVis job of the t-SNE progression, the report's map table and the end behaviour: the
  // first seed's full CLRVis (no ablation, no noise) at the config's M (a break-even sweep
  // names its M)
  const JobSpec* first_clrvis = &e.jobs.front();
  const int config_m = e.base.labeler.simulated_human.ranked_clusters;
  for (const JobSpec& j : e.jobs) {
    const ExperimentMethod& m = j.method;
    if (j.seed == plan.first_seed && m.kind == ExperimentMethod::Kind::kClrvis &&
        m.ablation == ExperimentMethod::Ablation::kNone && m.noise_percent == 0 &&
        (m.ranked_clusters == 0 || m.ranked_clusters == config_m)) {
      first_clrvis = &j;
      break;
    }
  }
  info.map_method = first_clrvis->method.Name();
  info.map_gaps = MapGapsOf(maps, first_clrvis->method, first_clrvis->seed);
  std::string report = Report(info, rows, summary);
  if (plan.mode == ExperimentMode::kBreakEven) {
    const double per_comparison = SecondsPerComparison(plan, e.base);
    const BreakEven analysis = AnalyseBreakEven(rows, plan.ranking_seconds, per_comparison);
    CLRVIS_RETURN_IF_ERROR(WriteBreakEven(plan.out, analysis));
    report += "\n" + BreakEvenSection(analysis, per_comparison);
  }
  CLRVIS_RETURN_IF_ERROR(ReplaceFile(plan.out + "/report.md", report));
  if (!e.figures) return Status::Ok();
  DrawFigures(plan, env, *first_clrvis, info.map_gaps);
  if (plan.mode == ExperimentMode::kBreakEven) DrawBreakEven(plan.out, env);
  // what the first CLRVis seed's agent does at the end (the paper's end-behaviour figure)
  double oracle_return = 0;
  if (const Status s = WriteEndBehaviour(first_clrvis->run_dir(), plan.out + "/end_behaviour.png",
                                         8, &oracle_return);
      !s.ok()) {
    std::fprintf(stderr, "experiment: no end_behaviour.png (%s)\n", s.ToString().c_str());
  } else {
    std::printf(
        "experiment: end_behaviour.png: an episode of %s's final policy, oracle return %.3f\n",
        first_clrvis->name.c_str(), oracle_return);
  }
  return Status::Ok();
}

}  // namespace clrvis::cli
