// ExperimentMethod: what a job of `clrvis experiment` runs: CLRVis with the simulated human,
// DRLHP with the oracle's comparisons (in the short-term figure at CLRVis's human seconds per
// round; in the long-term one with a total of comparisons over the run on DRLHP's schedule),
// (or, for the break-even sweep, at a given number of comparisons per round), CLRVis at a
// given M, CLRVis with one of the paper's design choices taken out (the ablations), CLRVis with
// a simulated human who errs (the noise sweep), or PPO on the oracle reward. Methods order as the
// figures and tables list them: clrvis (and its variants), drlhp, drlhp-N by N, oracle. Plain
// value.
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
  // CLRVis only: the ablations of the paper's design choices (docs/experiment.md)
  enum class Ablation : uint8_t {
    kNone,
    kNoMixedPolicy,    // the map's states from the current policy alone (learner.mixed_policy)
    kContrastiveOnly,  // the map from the image encoder alone (embedder.blocks: contrastive)
    kRewardOnly,       // ... from the reward model's embedding alone (embedder.blocks: reward)
  };
  Ablation ablation = Ablation::kNone;
  // CLRVis only: the simulated human's error rate in percent (labeler.simulated_human.noise:
  // the experiment's --noise-kind says which noise); 0: noise-free
  int noise_percent = 0;

  static ExperimentMethod Clrvis(int ranked_clusters = 0) {
    ExperimentMethod m;
    m.ranked_clusters = ranked_clusters;
    return m;
  }
  static ExperimentMethod ClrvisWithout(Ablation ablation) {
    ExperimentMethod m;
    m.ablation = ablation;
    return m;
  }
  static ExperimentMethod NoisyClrvis(int noise_percent) {
    ExperimentMethod m;
    m.noise_percent = noise_percent;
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

  // "clrvis", "clrvis-mM", "clrvis-nomix", "clrvis-contrastive", "clrvis-reward", "clrvis-nP"
  // (P percent noise), "drlhp", "drlhp-N", "drlhp-rB", "oracle": in job names, CSVs and the
  // report
  std::string Name() const;
  static StatusOr<ExperimentMethod> Parse(const std::string& name);

  bool takes_feedback() const { return kind != Kind::kOracle; }
  bool operator<(const ExperimentMethod& o) const {
    return std::tie(kind, drlhp_total, drlhp_per_round, ranked_clusters, ablation, noise_percent) <
           std::tie(o.kind, o.drlhp_total, o.drlhp_per_round, o.ranked_clusters, o.ablation,
                    o.noise_percent);
  }
  bool operator==(const ExperimentMethod& o) const { return !(*this < o) && !(o < *this); }
};

}  // namespace clrvis::cli
