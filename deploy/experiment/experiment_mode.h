// ExperimentMode: which comparison `clrvis experiment` makes (deploy/experiment/experiment_plan.h
// lists each one's jobs): short (the paper's short-term figure), long (its long-term one),
// break-even (both methods' feedback swept), ablation (the paper's design choices taken out),
// noise (a simulated human who errs). Its name in plan.json and on the command line.
#pragma once

#include <optional>
#include <string>

namespace clrvis::cli {

enum class ExperimentMode { kShort, kLong, kBreakEven, kAblation, kNoise };
// "short", "long", "break-even", "ablation", "noise"
const char* ExperimentModeName(ExperimentMode mode);
// "short-term", "long-term", "break-even sweep", "ablations", "noise sweep": for titles
const char* ExperimentModeTitle(ExperimentMode mode);
// The mode of that name, or nullopt.
std::optional<ExperimentMode> ExperimentModeOf(const std::string& name);

}  // namespace clrvis::cli
