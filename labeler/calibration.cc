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

}  // namespace

StatusOr<std::map<std::string, LabelingTimes>> CalibrateFromLogs(
    const std::vector<std::string>& files, const CalibrationOptions& options) {
  if (options.skip_first < 0) return InvalidArgument("skip_first must be >= 0");
  std::map<std::string, LabelingTimes> out;
  for (const std::string& file : files) {
    CLRVIS_ASSIGN_OR_RETURN(std::vector<LoggedRanking> records, ReadRankingLog(file));
    for (size_t k = static_cast<size_t>(options.skip_first); k < records.size(); ++k) {
      out[records[k].env].seconds.push_back(records[k].human_seconds);
    }
  }
  if (out.empty()) return InvalidArgument("the logs hold no rankings to calibrate from");
  for (auto& [env, times] : out) Summarise(&times);
  return out;
}

StatusOr<std::map<std::string, LabelingTimes>> CalibrateFromComparisonLogs(
    const std::vector<std::string>& files, const CalibrationOptions& options) {
  if (options.skip_first < 0) return InvalidArgument("skip_first must be >= 0");
  std::map<std::string, LabelingTimes> out;
  for (const std::string& file : files) {
    CLRVIS_ASSIGN_OR_RETURN(std::vector<PairAnswer> answers, ReadComparisonLog(file));
    for (size_t k = static_cast<size_t>(options.skip_first); k < answers.size(); ++k) {
      LabelingTimes& t = out[answers[k].env];
      t.seconds.push_back(answers[k].seconds);
      if (answers[k].choice == PairChoice::kSkip) ++t.skipped;
    }
  }
  if (out.empty()) return InvalidArgument("the comparison logs hold no answers to calibrate from");
  for (auto& [env, times] : out) Summarise(&times);
  return out;
}

}  // namespace clrvis
