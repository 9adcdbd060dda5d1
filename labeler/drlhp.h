// The DRLHP baseline labeler (the paper's comparison): single-state comparisons (snippet
// length 1) between states of the round, labelled from the oracle reward, 3 s of human time
// each (the lower bound of Christiano et al.), on a hyperbolic label schedule.
//
// The teacher is noise-free by default, as in the paper. B-Pref's noisy teachers are options:
// a mistake probability (the label flips), Bradley-Terry sampling with a temperature
// (P(a > b) = sigmoid((r_a - r_b) / beta)), and an equal-preference threshold (|r_a - r_b| below
// it gives 0.5). Pure functions of their inputs and the RNG.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/feedback.h"
#include "core/status.h"

namespace clrvis {

class YamlFields;

struct TeacherConfig {
  double mistake_probability = 0.0;  // B-Pref "mistake"; 0 in the paper
  double beta = 0.0;                 // Bradley-Terry temperature; 0 = deterministic (paper)
  double equal_threshold = 0.0;      // B-Pref "equal"; 0 in the paper
  Status Validate(const std::string& file) const;
};

void ReadFields(YamlFields* fields, TeacherConfig* out);

struct LabeledState {
  uint64_t id = 0;
  double oracle_reward = 0;
};

// `count` comparisons between uniformly drawn distinct states of `states`, labelled by the
// teacher and charged `seconds_each` of human time.
StatusOr<ComparisonSet> DrlhpLabel(const std::vector<LabeledState>& states, int64_t count,
                                   const TeacherConfig& teacher, double seconds_each,
                                   uint32_t round, const std::string& labeler_id,
                                   std::mt19937_64* rng);

// DRLHP's queries selected by the disagreement of an ensemble of reward models (Christiano et
// al. 2017): candidates x count pairs of distinct states drawn uniformly, each scored by the
// variance over the members k of the preference they predict, sigmoid(r_k(a) - r_k(b)); the
// count most disputed (a tie: the one drawn first) are labelled by the teacher, in that order.
// predicted[k][i] is member k's reward of states[i]; at least 2 members.
constexpr int kMaxCandidatesPerQuery = 1000;
// The pairs alone (indices into the states), for a person to compare: `count` uniform pairs of
// distinct states, as DrlhpLabel draws them; and the `count` most disputed of candidates x
// count, as DrlhpLabelByDisagreement picks them (predicted[k][i]: member k's reward of state i).
std::vector<std::pair<size_t, size_t>> UniformPairs(size_t states, int64_t count,
                                                    std::mt19937_64* rng);
StatusOr<std::vector<std::pair<size_t, size_t>>> DisputedPairs(
    const std::vector<std::vector<float>>& predicted, int64_t count, int candidates,
    std::mt19937_64* rng);
StatusOr<ComparisonSet> DrlhpLabelByDisagreement(const std::vector<LabeledState>& states,
                                                 const std::vector<std::vector<float>>& predicted,
                                                 int64_t count, int candidates,
                                                 const TeacherConfig& teacher, double seconds_each,
                                                 uint32_t round, const std::string& labeler_id,
                                                 std::mt19937_64* rng);

// The label schedule. Round 0 (states from the initial, random policy) gets
// round(initial_fraction * total); the rest is split over rounds k = 1..K in proportion to
// DRLHP's hyperbolic rate
//     w_k = 2e6 / (T_k + 2e6),   T_k = k * steps_per_round (env steps at round k),
// by largest-remainder rounding, so the counts are integers that sum exactly to `total`.
struct DrlhpScheduleConfig {
  int64_t total = 1000;              // comparisons over the run
  double initial_fraction = 0.25;    // paper: 25% for the initial reward model
  int rounds = 8;                    // feedback rounds after the initial one (K)
  int64_t steps_per_round = 250000;  // paper: 250k (Reacher, Swimmer), 100k (HalfCheetah)
};
StatusOr<std::vector<int64_t>> DrlhpSchedule(const DrlhpScheduleConfig& config);
void ReadFields(YamlFields* fields, DrlhpScheduleConfig* out);

// Equal-human-time mode: as many comparisons as fit in the seconds CLRVis spends per round.
int64_t EqualTimeComparisons(double clrvis_seconds_per_round, double seconds_each);

}  // namespace clrvis
