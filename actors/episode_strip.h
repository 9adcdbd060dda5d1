// What a trained agent does (the paper's end-behaviour figure): one episode of a policy acting
// with its mean action, `frames` rendered frames evenly spaced over it (the last at the
// episode's end) side by side in one image, 4 white pixels apart, and the episode's oracle
// return. Deterministic for a seed (the env's reset).
#pragma once

#include <cstdint>

#include "actors/env.h"
#include "actors/renderer.h"
#include "core/image.h"
#include "core/nn/policy_snapshot.h"
#include "core/status.h"

namespace clrvis {

struct EpisodeStrip {
  Image strip;
  double oracle_return = 0;
  int steps = 0;
};

StatusOr<EpisodeStrip> RenderEpisodeStrip(Env* env, Renderer* renderer, SnapshotPolicy* policy,
                                          int frames, uint64_t seed);

}  // namespace clrvis
