#include "labeler/drlhp.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/yaml_fields.h"

namespace clrvis {

Status TeacherConfig::Validate(const std::string& file) const {
  if (!(mistake_probability >= 0 && mistake_probability <= 0.5)) {
    return FieldError(file, "teacher.mistake_probability", "a probability in [0, 0.5]");
  }
  if (!(beta >= 0)) return FieldError(file, "teacher.beta", "a temperature >= 0");
  if (!(equal_threshold >= 0)) return FieldError(file, "teacher.equal_threshold", "a number >= 0");
  return Status::Ok();
}

namespace {

// the teacher's preference of a over b, whose oracle rewards differ by `diff`
float Preference(const TeacherConfig& teacher, double diff, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  float preference;
  if (std::abs(diff) <= teacher.equal_threshold && teacher.equal_threshold > 0) {
    preference = 0.5f;
  } else if (teacher.beta > 0) {
    preference = u(*rng) < 1.0 / (1.0 + std::exp(-diff / teacher.beta)) ? 1.f : 0.f;
  } else {
    preference = diff > 0 ? 1.f : (diff < 0 ? 0.f : 0.5f);
  }
  if (teacher.mistake_probability > 0 && preference != 0.5f &&
      u(*rng) < teacher.mistake_probability) {
    preference = 1.f - preference;
  }
  return preference;
}

// a uniform pair of distinct states
std::pair<size_t, size_t> DrawPair(size_t states, std::mt19937_64* rng) {
  std::uniform_int_distribution<size_t> pick(0, states - 1);
  const size_t a = pick(*rng);
  size_t b = pick(*rng);
  while (b == a) b = pick(*rng);
  return {a, b};
}

Status CheckAsk(const std::vector<LabeledState>& states, int64_t count,
                const TeacherConfig& teacher) {
  CLRVIS_RETURN_IF_ERROR(teacher.Validate("teacher"));
  if (states.size() < 2) return InvalidArgument("DRLHP needs at least two states to compare");
  if (count < 1) return InvalidArgument("DRLHP asked for " + std::to_string(count) + " pairs");
  return Status::Ok();
}

}  // namespace

StatusOr<ComparisonSet> DrlhpLabel(const std::vector<LabeledState>& states, int64_t count,
                                   const TeacherConfig& teacher, double seconds_each,
                                   uint32_t round, const std::string& labeler_id,
                                   std::mt19937_64* rng) {
  CLRVIS_RETURN_IF_ERROR(CheckAsk(states, count, teacher));
  ComparisonSet set;
  set.round = round;
  set.labeler_id = labeler_id;
  set.pairs.reserve(static_cast<size_t>(count));
  for (int64_t k = 0; k < count; ++k) {
    const auto [a, b] = DrawPair(states.size(), rng);
    const float preference =
        Preference(teacher, states[a].oracle_reward - states[b].oracle_reward, rng);
    set.pairs.push_back({states[a].id, states[b].id, preference});
  }
  set.human_seconds = seconds_each * static_cast<double>(count);
  return set;
}

std::vector<std::pair<size_t, size_t>> UniformPairs(size_t states, int64_t count,
                                                    std::mt19937_64* rng) {
  std::vector<std::pair<size_t, size_t>> pairs;
  if (states < 2) return pairs;
  for (int64_t k = 0; k < count; ++k) pairs.push_back(DrawPair(states, rng));
  return pairs;
}

StatusOr<std::vector<std::pair<size_t, size_t>>> DisputedPairs(
    const std::vector<std::vector<float>>& predicted, int64_t count, int candidates,
    std::mt19937_64* rng) {
  if (predicted.size() < 2) {
    return InvalidArgument("query selection by disagreement needs an ensemble of 2 or more, not " +
                           std::to_string(predicted.size()));
  }
  const size_t states = predicted[0].size();
  for (const std::vector<float>& member : predicted) {
    if (member.size() != states) {
      return InvalidArgument("the members predicted " + std::to_string(member.size()) + " and " +
                             std::to_string(states) + " rewards");
    }
  }
  if (states < 2) return InvalidArgument("DRLHP needs at least two states to compare");
  if (count < 1) return InvalidArgument("DRLHP asked for " + std::to_string(count) + " pairs");
  if (candidates < 1 || candidates > kMaxCandidatesPerQuery) {
    return InvalidArgument("candidates per query must be 1.." +
                           std::to_string(kMaxCandidatesPerQuery));
  }
  const size_t drawn = static_cast<size_t>(count) * static_cast<size_t>(candidates);
  std::vector<std::pair<size_t, size_t>> pairs(drawn);
  std::vector<double> variance(drawn);
  const double members = static_cast<double>(predicted.size());
  for (size_t q = 0; q < drawn; ++q) {
    pairs[q] = DrawPair(states, rng);
    double sum = 0, squares = 0;
    for (const std::vector<float>& r : predicted) {
      const double p = 1.0 / (1.0 + std::exp(-(static_cast<double>(r[pairs[q].first]) -
                                               static_cast<double>(r[pairs[q].second]))));
      sum += p;
      squares += p * p;
    }
    const double mean = sum / members;
    variance[q] = std::max(0.0, squares / members - mean * mean);
  }
  // the most disputed first; a tie keeps the order drawn
  std::vector<size_t> order(drawn);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&variance](size_t x, size_t y) { return variance[x] > variance[y]; });
  std::vector<std::pair<size_t, size_t>> disputed;
  for (int64_t k = 0; k < count; ++k) disputed.push_back(pairs[order[static_cast<size_t>(k)]]);
  return disputed;
}

StatusOr<ComparisonSet> DrlhpLabelByDisagreement(const std::vector<LabeledState>& states,
                                                 const std::vector<std::vector<float>>& predicted,
                                                 int64_t count, int candidates,
                                                 const TeacherConfig& teacher, double seconds_each,
                                                 uint32_t round, const std::string& labeler_id,
                                                 std::mt19937_64* rng) {
  CLRVIS_RETURN_IF_ERROR(CheckAsk(states, count, teacher));
  if (!predicted.empty() && predicted[0].size() != states.size()) {
    return InvalidArgument("a member predicted " + std::to_string(predicted[0].size()) +
                           " rewards for " + std::to_string(states.size()) + " states");
  }
  CLRVIS_ASSIGN_OR_RETURN(const auto pairs, DisputedPairs(predicted, count, candidates, rng));
  ComparisonSet set;
  set.round = round;
  set.labeler_id = labeler_id;
  for (const auto& [a, b] : pairs) {
    const float preference =
        Preference(teacher, states[a].oracle_reward - states[b].oracle_reward, rng);
    set.pairs.push_back({states[a].id, states[b].id, preference});
  }
  set.human_seconds = seconds_each * static_cast<double>(count);
  return set;
}

StatusOr<std::vector<int64_t>> DrlhpSchedule(const DrlhpScheduleConfig& c) {
  if (c.total < 1 || c.rounds < 0 || c.steps_per_round < 1 ||
      !(c.initial_fraction >= 0 && c.initial_fraction <= 1)) {
    return InvalidArgument(
        "DRLHP schedule needs total >= 1, rounds >= 0, steps_per_round >= 1 "
        "and initial_fraction in [0, 1]");
  }
  std::vector<int64_t> counts(static_cast<size_t>(c.rounds) + 1, 0);
  counts[0] =
      c.rounds == 0 ? c.total : static_cast<int64_t>(std::llround(c.initial_fraction * c.total));
  const int64_t rest = c.total - counts[0];
  if (c.rounds == 0 || rest == 0) return counts;
  std::vector<double> share(static_cast<size_t>(c.rounds));
  double sum = 0;
  for (int k = 1; k <= c.rounds; ++k) {
    const double t = static_cast<double>(k) * static_cast<double>(c.steps_per_round);
    share[k - 1] = 2e6 / (t + 2e6);
    sum += share[k - 1];
  }
  // largest remainder: floors first, then one more to the largest fractional parts
  std::vector<std::pair<double, int>> remainders;
  int64_t given = 0;
  for (int k = 1; k <= c.rounds; ++k) {
    const double exact = rest * share[k - 1] / sum;
    counts[k] = static_cast<int64_t>(std::floor(exact));
    given += counts[k];
    remainders.push_back({exact - std::floor(exact), k});
  }
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  for (int64_t i = 0; i < rest - given; ++i) ++counts[remainders[static_cast<size_t>(i)].second];
  return counts;
}

int64_t EqualTimeComparisons(double clrvis_seconds_per_round, double seconds_each) {
  if (!(seconds_each > 0) || !(clrvis_seconds_per_round > 0)) return 0;
  return static_cast<int64_t>(std::floor(clrvis_seconds_per_round / seconds_each + 1e-9));
}

}  // namespace clrvis
