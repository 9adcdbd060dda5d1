// The learner's loop options from a run config: what `clrvis learner` runs with, and what
// reading a run's checkpoint back needs (its shapes are the config's).
#pragma once

#include <cstdint>
#include <string>

#include "deploy/run/run_config.h"
#include "learner/clrvis_loop.h"

namespace clrvis {

// seed_offset: added to env.seed (a node's --seed); run_dir: the run's folder
LoopOptions LoopOptionsOf(const RunConfig& config, uint64_t seed_offset,
                          const std::string& run_dir);

}  // namespace clrvis
