#include "deploy/experiment/experiment_data.h"

#include <cmath>
#include <utility>

#include "core/files.h"
#include "deploy/experiment/break_even.h"
#include "deploy/experiment/experiment_results.h"
#include "deploy/experiment/job_folder.h"
#include "deploy/run/csv_table.h"

namespace clrvis::cli {
namespace {

// jobs.csv of `dir`, if it has one, every row checked
Status ReadJobTimes(const std::string& dir, std::vector<ExperimentData::JobTime>* out) {
  const std::string path = dir + "/jobs.csv";
  if (!PathExists(path)) return Status::Ok();
  CLRVIS_ASSIGN_OR_RETURN(const CsvTable table, ReadCsvWithHeader(path, kJobsCsvHeader));
  for (size_t k = 1; k < table.size(); ++k) {
    const std::vector<std::string>& f = table[k];
    const std::string where = path + ":" + std::to_string(k + 1) + ": ";
    if (f.size() != 5) return InvalidArgument(where + "expected 5 fields");
    auto method = ExperimentMethod::Parse(f[1]);
    if (!method.ok()) {
      return InvalidArgument(where + "field 'method': " + method.status().message());
    }
    double seconds = 0;
    if (!ParseCsvNumber(f[4], &seconds) || !std::isfinite(seconds) || seconds < 0) {
      return InvalidArgument(where + "field 'seconds': expected a number >= 0, got '" + f[4] + "'");
    }
    if (f[3].empty()) return InvalidArgument(where + "field 'host': empty");
    out->push_back({*method, f[3], seconds});
  }
  return Status::Ok();
}

// break_even.csv of `dir`, if it has one, every row checked: the header, 13 fields, a whole M,
// numbers where numbers belong, the bounds' words, P in [0, 1]
Status ReadBreakEven(const std::string& dir, std::vector<std::vector<std::string>>* out) {
  const std::string path = dir + "/break_even.csv";
  if (!PathExists(path)) return Status::Ok();
  CLRVIS_ASSIGN_OR_RETURN(CsvTable table, ReadCsvWithHeader(path, kBreakEvenCsvHeader));
  const std::vector<std::string>& header = table[0];
  for (size_t k = 1; k < table.size(); ++k) {
    const std::vector<std::string>& f = table[k];
    const std::string where = path + ":" + std::to_string(k + 1) + ": ";
    if (f.empty()) continue;
    if (f.size() != header.size()) {
      return InvalidArgument(where + "expected " + std::to_string(header.size()) + " fields");
    }
    for (size_t c = 0; c < f.size(); ++c) {
      const std::string& name = header[c];
      double v = 0;
      const bool bound = name.size() > 6 && name.compare(name.size() - 6, 6, "_bound") == 0;
      if (bound ? !(f[c].empty() || f[c] == "at_most" || f[c] == "above")
                : !ParseCsvNumber(f[c], &v) || !std::isfinite(v) ||
                      (c < 2 && (v != std::floor(v) || v < 1 || v > 1e6)) ||
                      (name.compare(0, 2, "p_") == 0 && (v < 0 || v > 1))) {
        return InvalidArgument(where + "field '" + name + "': unexpected '" + f[c] + "'");
      }
    }
  }
  *out = std::move(table);
  return Status::Ok();
}

}  // namespace

StatusOr<ExperimentData> ReadExperimentData(const std::string& dir) {
  const std::string path = dir + "/results.csv";
  if (!PathExists(path)) return NotFound(path + ": no such file (an experiment's results)");
  CLRVIS_ASSIGN_OR_RETURN(const CsvTable table, ReadCsvWithHeader(path, kResultsCsvHeader));
  ExperimentData e;
  e.name = LastPathPart(dir);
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
      if (!ParseCsvNumber(f[static_cast<size_t>(i) + 2], &v[i]) ||
          (i < 4 && !std::isfinite(v[i]))) {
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
  CLRVIS_RETURN_IF_ERROR(ReadBreakEven(dir, &e.break_even));
  CLRVIS_ASSIGN_OR_RETURN(e.maps, ReadMapsCsv(dir, e.env));
  CLRVIS_RETURN_IF_ERROR(ReadJobTimes(dir, &e.job_times));
  if (PathExists(dir + "/report.md")) {
    CLRVIS_ASSIGN_OR_RETURN(const std::string report, ReadFileUpTo(dir + "/report.md", 1 << 20));
    e.made_by = ParseReportProvenance(report);
    if (!e.made_by.build.empty() && !IsBuildName(e.made_by.build)) {
      return InvalidArgument(dir + "/report.md: the build it names holds a '|' or is too long");
    }
  }
  return e;
}

}  // namespace clrvis::cli
