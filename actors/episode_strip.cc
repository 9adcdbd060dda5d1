#include "actors/episode_strip.h"

#include <algorithm>
#include <string>
#include <vector>

namespace clrvis {

StatusOr<EpisodeStrip> RenderEpisodeStrip(Env* env, Renderer* renderer, SnapshotPolicy* policy,
                                          int frames, uint64_t seed) {
  const int length = env->spec().episode_length;
  if (frames < 1 || frames > length) {
    return InvalidArgument("frames must be 1.." + std::to_string(length) + ", got " +
                           std::to_string(frames));
  }
  const PolicySnapshot& snapshot = policy->snapshot();
  if (snapshot.obs_dim != env->obs_dim() || snapshot.act_dim != env->act_dim()) {
    return InvalidArgument("the policy is for " + snapshot.env + ", not " + env->spec().name);
  }
  constexpr int kGap = 4;
  CLRVIS_RETURN_IF_ERROR(env->Reset(seed));
  EpisodeStrip out;
  std::vector<double> action(static_cast<size_t>(env->act_dim()));
  Image frame;
  int next = 0;
  for (int t = 1; t <= length; ++t) {
    policy->Mean(env->obs(), action.data());
    StepResult r;
    CLRVIS_RETURN_IF_ERROR(env->Step(action.data(), &r));
    out.oracle_return += r.oracle_reward;
    ++out.steps;
    // frame k at step ceil((k + 1) * length / frames)
    if (next < frames && t == ((next + 1) * length + frames - 1) / frames) {
      CLRVIS_RETURN_IF_ERROR(renderer->Render(env->data(), &frame));
      if (out.strip.rgb.empty()) {
        out.strip.width = frames * frame.width + (frames - 1) * kGap;
        out.strip.height = frame.height;
        out.strip.rgb.assign(static_cast<size_t>(out.strip.width) * out.strip.height * 3, 255);
      }
      const int x0 = next * (frame.width + kGap);
      for (int y = 0; y < frame.height; ++y) {
        std::copy_n(frame.rgb.begin() + static_cast<size_t>(y) * frame.width * 3, frame.width * 3,
                    out.strip.rgb.begin() + (static_cast<size_t>(y) * out.strip.width + x0) * 3);
      }
      ++next;
    }
    if (r.truncated || r.terminated) break;
  }
  return out;
}

}  // namespace clrvis
