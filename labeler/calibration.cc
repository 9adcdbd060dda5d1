#include "labeler/calibration.h"

#include <algorithm>
#include <cmath>

#include "core/comparison_log.h"
#include "core/ranking_log.h"

namespace clrvis {
namespace {

void Summarise(LabelingTimes* t) {
  std::vector<double> s = t->seconds;
  std::sort(s.begin(), s.end());
  const size_t n = s.size();
  double sum = 0;
  for (double x : s) sum += x;
  t->mean = sum / n;
  t->median = n % 2 == 1 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  t->min = s.front();
  t->max = s.back();
  double ss = 0;
  for (double x : s) ss += (x - t->mean) * (x - t->mean);
  t->standard_error = n > 1 ? std::sqrt(ss / (n - 1) / n) : 0.0;
  const size_t usable = n - static_cast<size_t>(t->skipped);
  t->per_usable = usable > 0 ? sum / usable : 0.0;
}

// Each file's records (read by `read`) from its skip_first-th on, added per environment by
// `add`, then summarised; `none`: the error when no record is left.
template <typename Record, typename Add>
StatusOr<std::map<std::string, LabelingTimes>> Calibrate(
    const std::vector<std::string>& files, const CalibrationOptions& options,
    StatusOr<std::vector<Record>> (*read)(const std::string&), Add add, const char* none) {
  if (options.skip_first < 0) return InvalidArgument("skip_first must be >= 0");
  std::map<std::string, LabelingTimes> out;
  for (const std::string& file : files) {
    CLRVIS_ASSIGN_OR_RETURN(const std::vector<Record> records, read(file));
    for (size_t k = static_cast<size_t>(options.skip_first); k < records.size(); ++k) {
      add(records[k], &out[records[k].env]);
    }
  }
  if (out.empty()) return InvalidArgument(none);
  for (auto& [env, times] : out) Summarise(&times);
  return out;
}

}  // namespace

StatusOr<std::map<std::string, LabelingTimes>> CalibrateFromLogs(
    const std::vector<std::string>& files, const CalibrationOptions& options) {
  return Calibrate<LoggedRanking>(
      files, options, &ReadRankingLog,
      [](const LoggedRanking& r, LabelingTimes* t) { t->seconds.push_back(r.human_seconds); },
      "the logs hold no rankings to calibrate from");
}

StatusOr<std::map<std::string, LabelingTimes>> CalibrateFromComparisonLogs(
    const std::vector<std::string>& files, const CalibrationOptions& options) {
  return Calibrate<PairAnswer>(
      files, options, &ReadComparisonLog,
      [](const PairAnswer& a, LabelingTimes* t) {
        t->seconds.push_back(a.seconds);
        if (a.choice == PairChoice::kSkip) ++t->skipped;
      },
      "the comparison logs hold no answers to calibrate from");
}

}  // namespace clrvis
