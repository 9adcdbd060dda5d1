// `clrvis oracle`: PPO on the oracle reward in one process, the "oracle" line of the paper's
// figures. Writes DIR/curve.csv (one row per update, the learner's schema: learner/run_logs.h;
// its clock in DIR/curve_wall.csv),
// DIR/episodes.csv (every training episode's oracle return), DIR/eval.csv (deterministic
// episodes of the final policy), DIR/final.ckpt and DIR/frames/ (the final policy's first
// evaluation episode).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numeric>

#include "actors/env.h"
#include "actors/renderer.h"
#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/run/run_config.h"
#include "learner/ppo_trainer.h"
#include "learner/run_logs.h"

namespace clrvis::cli {
namespace {

struct OracleArgs {
  std::string env = "reacher";
  std::string config;  // empty: deploy/configs/ENV.yaml
  int64_t steps = 1000000;
  uint64_t seed = 0;
  std::string out;
  std::string resume;
  int save_every = 0;  // updates; 0 = only at the end
  int eval_episodes = 5;
  int frames = 20;
};

// A resumed run's episodes.csv keeps its header and the episodes that ended by `global_step`
// (the checkpoint's): the ones after it are run again, and written again.
Status CutEpisodes(const std::string& path, int64_t global_step) {
  std::ifstream in(path);
  if (!in) return IoError("cannot read '" + path + "' to resume");
  std::string kept, line;
  std::getline(in, line);
  kept = line + "\n";
  while (std::getline(in, line)) {
    char* end = nullptr;
    const long long step = std::strtoll(line.c_str(), &end, 10);
    if (end == line.c_str() || *end != ',' || step > global_step) break;  // past it, or torn
    kept += line + "\n";
  }
  return ReplaceFile(path, kept);
}

// Runs `episodes` deterministic episodes; renders the first one's frames into frames_dir.
Status Evaluate(PpoTrainer* trainer, const std::string& model_file, int episodes, int frames,
                const std::string& frames_dir, std::vector<double>* returns) {
  const TrainerOptions& o = trainer->options();
  CLRVIS_ASSIGN_OR_RETURN(auto env, Env::Create(o.env, model_file));
  std::unique_ptr<Renderer> renderer;
  if (frames > 0) {
    CLRVIS_ASSIGN_OR_RETURN(renderer, Renderer::Create(env->model(), 100, 100, env->spec().camera));
    CLRVIS_RETURN_IF_ERROR(MakeDirectories(frames_dir));
  }
  std::vector<double> action(env->act_dim());
  for (int k = 0; k < episodes; ++k) {
    CLRVIS_RETURN_IF_ERROR(env->Reset(1000003ull + o.seed * 101 + k));
    double total = 0;
    const int length = env->spec().episode_length;
    const int every = std::max(1, length / std::max(1, frames));
    StepResult r;
    do {
      trainer->MeanAction(env->obs(), action.data());
      CLRVIS_RETURN_IF_ERROR(env->Step(action.data(), &r));
      total += r.oracle_reward;
      if (k == 0 && renderer && (env->step_in_episode() - 1) % every == 0) {
        Image image;
        CLRVIS_RETURN_IF_ERROR(renderer->Render(env->data(), &image));
        char name[64];
        std::snprintf(name, sizeof(name), "/step_%04d.png", env->step_in_episode());
        CLRVIS_RETURN_IF_ERROR(WritePng(image, frames_dir + name));
      }
    } while (!r.truncated && !r.terminated);
    returns->push_back(total);
  }
  return Status::Ok();
}

int RunOracle(const OracleArgs& args) {
  const std::string config_path =
      args.config.empty() ? "the shipped " + args.env + ".yaml" : args.config;
  auto config = args.config.empty() ? LoadShippedConfig(args.env) : LoadRunConfig(args.config);
  if (!config.ok()) return Fail("oracle", config.status(), 2);
  if (config->env.name != args.env) {
    return Fail("oracle",
                InvalidArgument(config_path + ": field 'env.name' is '" + config->env.name +
                                "' but --env is '" + args.env + "'"),
                2);
  }
  if (Status s = MakeDirectories(args.out); !s.ok()) return Fail("oracle", s);
  TrainerOptions options;
  options.env = args.env;
  options.seed = args.seed;
  options.ppo = config->ppo;
  options.total_steps = args.steps;
  OracleRewardSource reward(*FindTask(args.env));  // cannot fail: the config validated the name
  auto trainer = PpoTrainer::Create(options, EnvFactory(args.env, config->env.model_file), &reward);
  if (!trainer.ok()) return Fail("oracle", trainer.status(), 2);
  PpoTrainer& t = **trainer;
  const bool resuming = !args.resume.empty();
  if (resuming) {
    if (Status s = t.Load(args.resume); !s.ok()) return Fail("oracle", s, 2);
    std::cout << "oracle: resumed from " << args.resume << " at update " << t.update() << "\n";
  }
  // resumed: the curve's rows after the checkpoint's update are written again
  auto curve = CurveLog::Open(args.out, resuming ? t.update() : 0);
  if (!curve.ok()) return Fail("oracle", curve.status());
  if (resuming) {
    if (Status s = CutEpisodes(args.out + "/episodes.csv", t.global_step()); !s.ok()) {
      return Fail("oracle", s);
    }
  }
  std::ofstream episodes(args.out + "/episodes.csv", resuming ? std::ios::app : std::ios::trunc);
  if (!episodes) return Fail("oracle", IoError("cannot write into '" + args.out + "'"));
  if (!resuming) episodes << "env_steps,oracle_return,length\n";
  std::cout << "oracle: PPO on " << args.env << " (" << config_path << "), " << t.num_updates()
            << " updates of " << options.ppo.batch_per_rollout() << " steps, seed " << args.seed
            << "\n";
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> recent;
  int64_t last_print = 0;
  UpdateLog log;
  while (!t.done()) {
    if (Status s = t.Iterate(&log); !s.ok()) return Fail("oracle", s);
    for (const auto& e : log.episodes) {
      episodes << e.global_step << "," << e.oracle_return << "," << e.length << "\n";
      recent.push_back(e.oracle_return);
    }
    if (recent.size() > 20) recent.erase(recent.begin(), recent.end() - 20);
    const UpdateStats& s = log.stats;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (Status st = (*curve)->Append(log, /*round=*/0, elapsed); !st.ok()) {
      return Fail("oracle", st);
    }
    if (elapsed - last_print >= 2.0 || t.done()) {
      last_print = static_cast<int64_t>(elapsed);
      const double mean =
          recent.empty() ? 0 : std::accumulate(recent.begin(), recent.end(), 0.0) / recent.size();
      std::cout << std::fixed << std::setprecision(3) << "update " << log.update << "/"
                << t.num_updates() << "  steps " << log.global_step << "  return(20) " << mean
                << "  kl " << s.approx_kl << "  clip " << s.clip_fraction << "  ev "
                << s.explained_variance << "  " << std::setprecision(0)
                << log.global_step / std::max(elapsed, 1e-9) << " steps/s" << std::endl;
    }
    if (args.save_every > 0 && log.update % args.save_every == 0) {
      episodes.flush();
      // the curve's rows the checkpoint counts are on disk before it is
      if (Status st = (*curve)->Sync(); !st.ok()) return Fail("oracle", st);
      if (Status st = t.Save(args.out + "/checkpoint.ckpt"); !st.ok()) return Fail("oracle", st);
    }
  }
  if (Status s = t.Save(args.out + "/final.ckpt"); !s.ok()) return Fail("oracle", s);
  std::vector<double> returns;
  if (Status s = Evaluate(&t, config->env.model_file, args.eval_episodes, args.frames,
                          args.out + "/frames", &returns);
      !s.ok()) {
    return Fail("oracle", s);
  }
  std::ofstream eval(args.out + "/eval.csv");
  eval << "episode,oracle_return\n";
  double mean = 0;
  for (size_t k = 0; k < returns.size(); ++k) {
    eval << k << "," << returns[k] << "\n";
    mean += returns[k] / returns.size();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << std::setprecision(3) << "oracle: done in " << seconds << " s; final policy, "
            << returns.size() << " deterministic episodes: mean oracle return " << mean << " -> "
            << args.out << "/\n";
  return 0;
}

}  // namespace

void AddOracleCommand(CLI::App* app) {
  auto args = std::make_shared<OracleArgs>();
  auto* cmd = app->add_subcommand(
      "oracle", "Train PPO on the oracle reward (the paper's oracle line) in one process");
  cmd->add_option("--env", args->env, "reacher | swimmer | half_cheetah")
      ->check(CLI::IsMember(KnownEnvNames()))
      ->capture_default_str();
  cmd->add_option("--config", args->config,
                  "run config (default: ENV's shipped config; `clrvis config show ENV` prints it)");
  cmd->add_option("--steps", args->steps, "total environment steps")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 40))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed")->capture_default_str();
  cmd->add_option("--out", args->out, "output directory")->required();
  cmd->add_option("--resume", args->resume, "checkpoint to continue from (same config)");
  cmd->add_option("--save-every", args->save_every, "write OUT/checkpoint.ckpt every k updates")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--eval-episodes", args->eval_episodes, "deterministic episodes at the end")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames of the final policy to render")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  cmd->callback([args] { ExitCode() = RunOracle(*args); });
}

}  // namespace clrvis::cli
