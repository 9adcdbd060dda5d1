// Calibration of the simulated labelers' time from real sessions: reads the human labeler's
// ranking logs (core/ranking_log.h) and comparison logs (core/comparison_log.h) and summarises
// the seconds per ranking and per comparison, per environment. The paper charges the simulated
// human the average of a few real sessions' times (its appendix: "timed themselves for a small
// number of feedback iterations and used the average"); `clrvis calibrate` prints that average
// as the config line to use, and a comparison's as DRLHP's seconds_per_comparison.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct LabelingTimes {
  std::vector<double> seconds;  // of each ranking or answer, in log order
  double mean = 0, median = 0, min = 0, max = 0, standard_error = 0;
  // comparisons only: the answers that were `skip` (their seconds are in `seconds`: the person
  // spent them), and the seconds a usable comparison cost, every answer's seconds over the
  // answers not skipped (what a simulated DRLHP labeler, who never skips, is to be charged;
  // 0 when every answer was a skip)
  int skipped = 0;
  double per_usable = 0;
};

struct CalibrationOptions {
  // leave out each log's first rankings or answers (a person learning the page); 0 keeps all
  int skip_first = 0;
};

// Per environment ("" for lines without one). A malformed line is an error naming the file and
// line; an unterminated last line (a crash while writing) is left out. No rankings: an error.
StatusOr<std::map<std::string, LabelingTimes>> CalibrateFromLogs(
    const std::vector<std::string>& files, const CalibrationOptions& options = {});

// The same from comparison logs (the comparison page's answers). No answers: an error.
StatusOr<std::map<std::string, LabelingTimes>> CalibrateFromComparisonLogs(
    const std::vector<std::string>& files, const CalibrationOptions& options = {});

}  // namespace clrvis
