#include "deploy/experiment/experiment_mode.h"

namespace clrvis::cli {

const char* ExperimentModeName(ExperimentMode mode) {
  switch (mode) {
    case ExperimentMode::kShort:
      return "short";
    case ExperimentMode::kLong:
      return "long";
    case ExperimentMode::kBreakEven:
      return "break-even";
    case ExperimentMode::kAblation:
      return "ablation";
    case ExperimentMode::kNoise:
      return "noise";
  }
  return "?";
}

const char* ExperimentModeTitle(ExperimentMode mode) {
  switch (mode) {
    case ExperimentMode::kShort:
      return "short-term";
    case ExperimentMode::kLong:
      return "long-term";
    case ExperimentMode::kBreakEven:
      return "break-even sweep";
    case ExperimentMode::kAblation:
      return "ablations";
    case ExperimentMode::kNoise:
      return "noise sweep";
  }
  return "?";
}

std::optional<ExperimentMode> ExperimentModeOf(const std::string& name) {
  for (ExperimentMode m :
       {ExperimentMode::kShort, ExperimentMode::kLong, ExperimentMode::kBreakEven,
        ExperimentMode::kAblation, ExperimentMode::kNoise}) {
    if (name == ExperimentModeName(m)) return m;
  }
  return std::nullopt;
}

}  // namespace clrvis::cli
