// Calibration of the simulated human's time: reads the human labeler's ranking logs
// (core/ranking_log.h) and summarises the seconds per ranking per environment. The paper
// charges the simulated human the average of a few real sessions' times (its appendix: "timed
// themselves for a small number of feedback iterations and used the average"); `clrvis
// calibrate` prints that average as the config line to use.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct RankingTimes {
  std::vector<double> seconds;  // in log order
  double mean = 0, median = 0, min = 0, max = 0, standard_error = 0;
};

struct CalibrationOptions {
  // leave out each log's first rankings (a person learning the page); 0 keeps all
  int skip_first = 0;
};

// Per environment ("" for lines without one). A malformed line is an error naming the file and
// line; an unterminated last line (a crash while writing) is left out. No rankings: an error.
StatusOr<std::map<std::string, RankingTimes>> CalibrateFromLogs(
    const std::vector<std::string>& files, const CalibrationOptions& options = {});

}  // namespace clrvis
