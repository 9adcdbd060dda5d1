// `clrvis envs`, `clrvis render` and `clrvis config check`.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>

#include "actors/env.h"
#include "actors/renderer.h"
#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/run/run_config.h"
#include "embedder/npy.h"

namespace clrvis::cli {
namespace {

struct RenderArgs {
  std::string env = "reacher";
  uint64_t seed = 0;
  int steps = 50;
  int every = 1;
  int width = 100;
  int height = 100;
  std::string out;
  std::string model_file;
  std::string pixels_npy;  // also write every frame's pixels as one N x (h*w*3) float32 array
};

// Random-policy episodes of `args.env`, one PNG per `every` steps plus states.csv with each
// frame's observation and oracle reward.
int RunRender(const RenderArgs& args) {
  RenderConfig render{args.width, args.height};
  if (Status s = render.Validate("--width/--height"); !s.ok()) return Fail("render", s, 2);
  auto env = Env::Create(args.env, args.model_file);
  if (!env.ok()) return Fail("render", env.status(), 2);
  auto renderer = Renderer::Create((*env)->model(), args.width, args.height, (*env)->spec().camera);
  if (!renderer.ok()) return Fail("render", renderer.status());
  if (Status s = MakeDirectories(args.out); !s.ok()) return Fail("render", s);
  std::ofstream csv(args.out + "/states.csv");
  if (!csv) return Fail("render", IoError("cannot write '" + args.out + "/states.csv'"));
  csv << "frame,episode,step,oracle_reward";
  for (int i = 0; i < (*env)->obs_dim(); ++i) csv << ",obs" << i;
  csv << "\n";

  std::mt19937_64 rng(args.seed);
  std::vector<double> action((*env)->act_dim());
  if (Status s = (*env)->Reset(args.seed); !s.ok()) return Fail("render", s);
  int episode = 0, frames = 0;
  Image image;
  std::vector<float> pixels;
  const auto start = std::chrono::steady_clock::now();
  for (int t = 0; t < args.steps; ++t) {
    for (int i = 0; i < (*env)->act_dim(); ++i) {
      std::uniform_real_distribution<double> u((*env)->action_low()[i], (*env)->action_high()[i]);
      action[i] = u(rng);
    }
    StepResult result;
    if (Status s = (*env)->Step(action.data(), &result); !s.ok()) return Fail("render", s);
    if (t % args.every == 0) {
      if (Status s = (*renderer)->Render((*env)->data(), &image); !s.ok()) return Fail("render", s);
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%06d.png", frames);
      if (Status s = WritePng(image, args.out + "/" + name); !s.ok()) return Fail("render", s);
      if (!args.pixels_npy.empty()) {
        for (uint8_t v : image.rgb) pixels.push_back(v / 255.f);
      }
      csv << frames << "," << episode << "," << (*env)->step_in_episode() << ","
          << result.oracle_reward;
      for (int i = 0; i < (*env)->obs_dim(); ++i) csv << "," << (*env)->obs()[i];
      csv << "\n";
      ++frames;
    }
    if (result.truncated) {
      ++episode;
      if (Status s = (*env)->Reset(); !s.ok()) return Fail("render", s);
    }
  }
  if (!args.pixels_npy.empty()) {
    const Eigen::Index cols = static_cast<Eigen::Index>(args.width) * args.height * 3;
    const Eigen::MatrixXd m =
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            pixels.data(), frames, cols)
            .cast<double>();
    if (Status s = WriteNpy(args.pixels_npy, m, false); !s.ok()) return Fail("render", s);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "render: " << frames << " frames of " << args.env << " (" << args.width << "x"
            << args.height << ", " << args.steps << " steps, " << episode << " episodes done) in "
            << seconds << " s -> " << args.out << "/\n";
  return 0;
}

}  // namespace

void AddEnvsCommand(CLI::App* app) {
  auto* cmd = app->add_subcommand("envs", "List the environments with their dimensions");
  cmd->callback([] {
    std::printf("%-13s %7s %7s %10s %14s  %s\n", "env", "obs_dim", "act_dim", "frame_skip",
                "episode_steps", "oracle reward");
    const char* rewards[] = {"-|fingertip - fixed target| (reward_dist)",
                             "obs[1] * obs[2] (rotor angles)", "-|obs[1] - 1.25| (body angle)"};
    int i = 0;
    for (const auto& spec : AllEnvSpecs()) {
      std::printf("%-13s %7d %7d %10d %14d  %s\n", spec.name.c_str(), spec.obs_dim, spec.act_dim,
                  spec.frame_skip, spec.episode_length, rewards[i++]);
    }
  });
}

void AddRenderCommand(CLI::App* app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app->add_subcommand(
      "render", "Run a random policy and write the rendered frames a labeler would see");
  cmd->add_option("--env", args->env, "reacher | swimmer | half_cheetah")
      ->check(CLI::IsMember(KnownEnvNames()))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of resets and actions")->capture_default_str();
  cmd->add_option("--steps", args->steps, "environment steps to run")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--every", args->every, "write every k-th frame")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--width", args->width, "frame width in pixels")->capture_default_str();
  cmd->add_option("--height", args->height, "frame height in pixels")->capture_default_str();
  cmd->add_option("--model", args->model_file, "MJCF file instead of the built-in model");
  cmd->add_option("--out", args->out, "output directory")->required();
  cmd->add_option("--pixels-npy", args->pixels_npy,
                  "also write all frames' pixels in [0, 1] as one N x (h*w*3) float32 .npy");
  cmd->callback([args] { ExitCode() = RunRender(*args); });
}

void AddConfigCommand(CLI::App* app) {
  auto* cmd = app->add_subcommand("config", "Work with run configs");
  cmd->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto* check = cmd->add_subcommand("check", "Load and validate a config; print what is wrong");
  check->add_option("FILE", *file, "YAML config")->required();
  check->callback([file] {
    auto config = LoadRunConfig(*file);
    if (!config.ok()) {
      ExitCode() = Fail("config check", config.status(), 2);
      return;
    }
    std::cout << *file << ": OK (env " << config->env.name << ", seed " << config->env.seed
              << ")\n";
  });
  auto env = std::make_shared<std::string>();
  auto* show = cmd->add_subcommand(
      "show", "Print an environment's shipped config (the paper's settings), to copy and edit");
  show->add_option("ENV", *env, "reacher, swimmer or half_cheetah")->required();
  show->callback([env] {
    const char* text = ShippedConfigText(*env);
    if (text == nullptr) {
      ExitCode() = Fail(
          "config show",
          NotFound("no shipped config for '" + *env + "' (reacher, swimmer, half_cheetah)"), 2);
      return;
    }
    std::cout << text;
  });
}

}  // namespace clrvis::cli
