// For the tests of what reads results.csv: a row of one method's return, as the tests build
// their folders (the agreement columns and env steps left at their defaults).
#pragma once

#include "deploy/experiment/experiment_report.h"

namespace clrvis::cli {

inline Row ReturnRow(const ExperimentMethod& method, int seed, int round, double human_seconds,
                     double oracle_return) {
  Row r;
  r.method = method;
  r.seed = seed;
  r.round = round;
  r.human_seconds = human_seconds;
  r.oracle_return = oracle_return;
  return r;
}

}  // namespace clrvis::cli
