#include "deploy/experiment/experiment_maps.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "core/files.h"
#include "deploy/run/csv_table.h"
#include "embedder/map_quality.h"

namespace clrvis::cli {
namespace {

constexpr const char* kMapsHeader =
    "method,env,seed,round,states,mean_oracle_reward,neighbour_gap,gap_ratio";

// One map file's row; false (and `why`) when it is malformed.
bool ReadMap(const CsvTable& map, MapRow* row, std::string* why) {
  try {
    const int x = CsvColumn(map[0], "x"), y = CsvColumn(map[0], "y");
    const int reward = CsvColumn(map[0], "oracle_reward");
    if (x < 0 || y < 0 || reward < 0) throw std::invalid_argument("missing columns");
    Eigen::MatrixXd xy(static_cast<Eigen::Index>(map.size() - 1), 2);
    std::vector<double> r(map.size() - 1);
    double sum = 0;
    for (size_t k = 1; k < map.size(); ++k) {
      xy(static_cast<Eigen::Index>(k - 1), 0) = std::stod(map[k].at(x));
      xy(static_cast<Eigen::Index>(k - 1), 1) = std::stod(map[k].at(y));
      r[k - 1] = std::stod(map[k].at(reward));
      sum += r[k - 1];
    }
    const MapRewardGap gap = NeighbourRewardGap(xy, r);
    row->states = static_cast<int>(r.size());
    row->mean_oracle_reward = sum / static_cast<double>(r.size());
    row->neighbour_gap = gap.neighbours;
    row->gap_ratio = gap.ratio;
    return true;
  } catch (const std::exception& e) {  // a field that is not a number, or a missing column
    *why = e.what();
    return false;
  }
}

}  // namespace

std::vector<MapRow> ReadMapRows(const std::vector<JobSpec>& jobs) {
  std::vector<MapRow> rows;
  for (const JobSpec& job : jobs) {
    if (job.method.kind != ExperimentMethod::Kind::kClrvis || !job.finished()) continue;
    for (int round = 0; round < job.rounds; ++round) {
      char name[32];
      std::snprintf(name, sizeof(name), "/maps/round_%03d.csv", round);
      const std::string path = job.run_dir() + name;
      const CsvTable map = ReadCsv(path);
      if (map.size() < 2) continue;  // no such map, or no states on it
      MapRow row;
      row.method = job.method;
      row.seed = job.seed;
      row.round = round;
      std::string why;
      if (!ReadMap(map, &row, &why)) {
        std::fprintf(stderr, "experiment: %s: a malformed map (%s); left out\n", path.c_str(),
                     why.c_str());
        continue;
      }
      if (std::isnan(row.gap_ratio)) continue;  // fewer states than neighbours
      rows.push_back(row);
    }
  }
  return rows;
}

Status WriteMaps(const std::string& dir, const std::string& env, const std::vector<MapRow>& rows) {
  std::string csv = std::string(kMapsHeader) + "\n";
  char line[256];
  for (const MapRow& r : rows) {
    std::snprintf(line, sizeof(line), "%s,%s,%d,%d,%d,%.6g,%.6g,%.6g\n", r.method.Name().c_str(),
                  env.c_str(), r.seed, r.round, r.states, r.mean_oracle_reward, r.neighbour_gap,
                  r.gap_ratio);
    csv += line;
  }
  return ReplaceFile(dir + "/maps.csv", csv);
}

StatusOr<std::vector<MapRow>> ReadMapsCsv(const std::string& dir, std::string env) {
  const std::string path = dir + "/maps.csv";
  std::vector<MapRow> rows;
  if (!PathExists(path)) return rows;
  CLRVIS_ASSIGN_OR_RETURN(const CsvTable table, ReadCsvWithHeader(path, kMapsHeader));
  for (size_t k = 1; k < table.size(); ++k) {
    const std::vector<std::string>& f = table[k];
    const std::string where = path + ":" + std::to_string(k + 1) + ": ";
    if (f.size() != 8) return InvalidArgument(where + "expected 8 fields");
    auto method = ExperimentMethod::Parse(f[0]);
    if (!method.ok()) {
      return InvalidArgument(where + "field 'method': " + method.status().message());
    }
    if (method->kind != ExperimentMethod::Kind::kClrvis) {
      return InvalidArgument(where + "field 'method': only CLRVis methods have maps, not " + f[0]);
    }
    if (env.empty()) env = f[1];
    if (f[1] != env) return InvalidArgument(where + "field 'env': another env than " + env);
    double v[6];
    const char* names[] = {"seed",          "round",    "states", "mean_oracle_reward",
                           "neighbour_gap", "gap_ratio"};
    for (int i = 0; i < 6; ++i) {
      if (!ParseCsvNumber(f[static_cast<size_t>(i) + 2], &v[i]) || !std::isfinite(v[i])) {
        return InvalidArgument(where + "field '" + names[i] + "': expected a number, got '" +
                               f[static_cast<size_t>(i) + 2] + "'");
      }
    }
    for (int i = 0; i < 3; ++i) {
      if (v[i] != std::floor(v[i]) || v[i] < 0 || v[i] > 1e9) {
        return InvalidArgument(where + "field '" + names[i] + "': expected a whole number >= 0");
      }
    }
    MapRow row;
    row.method = *method;
    row.seed = static_cast<int>(v[0]);
    row.round = static_cast<int>(v[1]);
    row.states = static_cast<int>(v[2]);
    row.mean_oracle_reward = v[3];
    row.neighbour_gap = v[4];
    row.gap_ratio = v[5];
    rows.push_back(row);
  }
  return rows;
}

std::map<int, MapGapPoint> MapGapsOf(const std::vector<MapRow>& rows,
                                     const ExperimentMethod& method, int first_seed) {
  std::map<int, MapGapPoint> gaps;
  for (const MapRow& row : rows) {
    if (!(row.method == method) || std::isnan(row.gap_ratio)) continue;
    MapGapPoint& p = gaps[row.round];
    p.ratio = (p.ratio * p.seeds + row.gap_ratio) / (p.seeds + 1);
    p.neighbours = (p.neighbours * p.seeds + row.neighbour_gap) / (p.seeds + 1);
    ++p.seeds;
    if (row.seed == first_seed) p.first_seed_ratio = row.gap_ratio;
  }
  return gaps;
}

}  // namespace clrvis::cli
