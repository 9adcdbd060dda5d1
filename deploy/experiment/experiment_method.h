// ExperimentMethod: what a job of `clrvis experiment` runs: CLRVis with the simulated human,
// DRLHP with the oracle's comparisons (in the short-term figure at CLRVis's human seconds per
// round; in the long-term one with a total of comparisons over the run on DRLHP's schedule),
// (or, for the break-even sweep, at a given number of comparisons per round), CLRVis at a
// given M, or PPO on the oracle reward. Methods order as the figures and tables list them: clrvis,
// drlhp, drlhp-N by N, oracle. Plain value.
#pragma once

#include <cstdint>
#include <string>
#include <tuple>

#include "core/status.h"

namespace clrvis::cli {

struct ExperimentMethod {
  enum class Kind : uint8_t { kClrvis, kDrlhp, kOracle };
  Kind kind = Kind::kClrvis;
  // DRLHP only: comparisons over the whole run (long-term); 0: at CLRVis's seconds per round
  int64_t drlhp_total = 0;
  // DRLHP only: comparisons per round, whatever CLRVis's seconds (the break-even sweep)
  int drlhp_per_round = 0;
  // CLRVis only: the simulated human's M, clusters ranked per map (0: the config's)
  int ranked_clusters = 0;

  static ExperimentMethod Clrvis(int ranked_clusters = 0) {
    ExperimentMethod m;
    m.ranked_clusters = ranked_clusters;
    return m;
  }
  static ExperimentMethod Drlhp(int64_t total = 0) {
    ExperimentMethod m;
    m.kind = Kind::kDrlhp;
    m.drlhp_total = total;
    return m;
  }
  static ExperimentMethod DrlhpPerRound(int per_round) {
    ExperimentMethod m;
    m.kind = Kind::kDrlhp;
    m.drlhp_per_round = per_round;
    return m;
  }
  static ExperimentMethod Oracle() {
    ExperimentMethod m;
    m.kind = Kind::kOracle;
    return m;
  }

  // "clrvis", "clrvis-mM", "drlhp", "drlhp-N", "drlhp-rB", "oracle": in job names, CSVs and
  // the report
  std::string Name() const;
  static StatusOr<ExperimentMethod> Parse(const std::string& name);

  bool takes_feedback() const { return kind != Kind::kOracle; }
  bool operator<(const ExperimentMethod& o) const {
    return std::tie(kind, drlhp_total, drlhp_per_round, ranked_clusters) <
           std::tie(o.kind, o.drlhp_total, o.drlhp_per_round, o.ranked_clusters);
  }
  bool operator==(const ExperimentMethod& o) const {
    return kind == o.kind && drlhp_total == o.drlhp_total && drlhp_per_round == o.drlhp_per_round &&
           ranked_clusters == o.ranked_clusters;
  }
};

}  // namespace clrvis::cli
