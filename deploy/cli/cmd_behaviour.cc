// `clrvis behaviour RUN_DIR --out FILE.png`: what a run's trained agent does (the paper's
// end-behaviour figure): one episode of the policy in RUN/learner.ckpt, acting with its mean
// action, rendered by the actors' renderer as a strip of frames.
#include <cstdio>
#include <memory>

#include "actors/env.h"
#include "actors/episode_strip.h"
#include "actors/renderer.h"
#include "core/image.h"
#include "deploy/cli/cli.h"
#include "deploy/run/learner_options.h"
#include "deploy/run/run_config.h"
#include "learner/checkpoint_policy.h"

namespace clrvis::cli {
namespace {

struct BehaviourArgs {
  std::string run_dir, out;
  int frames = 8;
  int size = 200;  // pixels a frame side (the labeler's frames are 100)
  uint64_t seed = 0;
};

}  // namespace

Status WriteEndBehaviour(const std::string& run_dir, const std::string& png, int frames,
                         double* oracle_return, int size, uint64_t seed) {
  CLRVIS_ASSIGN_OR_RETURN(const RunConfig config, LoadRunConfig(run_dir + "/config.yaml"));
  CLRVIS_ASSIGN_OR_RETURN(
      PolicySnapshot snapshot,
      LoadCheckpointPolicy(LoopOptionsOf(config, 0, run_dir), run_dir + "/learner.ckpt"));
  CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<Env> env,
                          Env::Create(config.env.name, config.env.model_file));
  CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<Renderer> renderer,
                          Renderer::Create(env->model(), size, size, env->spec().camera));
  SnapshotPolicy policy(std::move(snapshot));
  CLRVIS_ASSIGN_OR_RETURN(EpisodeStrip strip, RenderEpisodeStrip(env.get(), renderer.get(), &policy,
                                                                 frames, config.env.seed + seed));
  CLRVIS_RETURN_IF_ERROR(WritePng(strip.strip, png));
  if (oracle_return != nullptr) *oracle_return = strip.oracle_return;
  return Status::Ok();
}

void AddBehaviourCommand(CLI::App* app) {
  auto args = std::make_shared<BehaviourArgs>();
  auto* cmd = app->add_subcommand(
      "behaviour",
      "Render what a run's trained agent does: one mean-action episode of the policy in "
      "RUN/learner.ckpt as a strip of frames (the paper's end-behaviour figure)");
  cmd->add_option("RUN", args->run_dir, "a run's folder (config.yaml, learner.ckpt)")->required();
  cmd->add_option("--out", args->out, "the PNG to write")->required();
  cmd->add_option("--frames", args->frames, "frames evenly spaced over the episode")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--size", args->size, "pixels a frame side")
      ->check(CLI::Range(16, 1024))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "the episode's reset (added to env.seed)")
      ->capture_default_str();
  cmd->callback([args] {
    double oracle_return = 0;
    const Status s = WriteEndBehaviour(args->run_dir, args->out, args->frames, &oracle_return,
                                       args->size, args->seed);
    if (!s.ok()) {
      ExitCode() = Fail("behaviour", s, s.code() == StatusCode::kInvalidArgument ? 2 : 1);
      return;
    }
    std::printf(
        "behaviour: %s: one episode of the policy in %s/learner.ckpt, oracle return "
        "%.3f\n",
        args->out.c_str(), args->run_dir.c_str(), oracle_return);
  });
}

}  // namespace clrvis::cli
