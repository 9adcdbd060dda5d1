// ExperimentMethod: what a job of `clrvis experiment` runs: CLRVis with the simulated human,
// DRLHP with the oracle's comparisons (in the short-term figure at CLRVis's human seconds per
// round; in the long-term one with a total of comparisons over the run on DRLHP's schedule),
// or PPO on the oracle reward. Methods order as the figures and tables list them: clrvis,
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

  static ExperimentMethod Clrvis() { return {Kind::kClrvis, 0}; }
  static ExperimentMethod Drlhp(int64_t total = 0) { return {Kind::kDrlhp, total}; }
  static ExperimentMethod Oracle() { return {Kind::kOracle, 0}; }

  // "clrvis", "drlhp", "drlhp-N", "oracle": in job names, CSVs and the report
  std::string Name() const;
  static StatusOr<ExperimentMethod> Parse(const std::string& name);

  bool takes_feedback() const { return kind != Kind::kOracle; }
  bool operator<(const ExperimentMethod& o) const {
    return std::tie(kind, drlhp_total) < std::tie(o.kind, o.drlhp_total);
  }
  bool operator==(const ExperimentMethod& o) const {
    return kind == o.kind && drlhp_total == o.drlhp_total;
  }
};

}  // namespace clrvis::cli
