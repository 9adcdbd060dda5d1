// PPO throughput on Reacher: wall time of `steps` env steps including every update, with the
// shipped rl-zoo config, next to the bare environment stepping rate (random actions, same
// env) measured in the same process, interleaved run by run. Prints medians over --runs and
// writes the learning curve of each run, so speed never hides a broken learner.
//
//   ppo_bench [--steps N] [--runs R] [--curve FILE.csv]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "actors/env.h"
#include "deploy/run/run_config.h"
#include "learner/ppo_trainer.h"

namespace clrvis {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// env steps per second of Env::Step with uniform random actions
double BareStepRate(int64_t steps) {
  auto env = std::move(Env::Create("reacher")).value();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  double action[2];
  (void)env->Reset(0);
  StepResult r;
  const auto start = Clock::now();
  for (int64_t t = 0; t < steps; ++t) {
    action[0] = u(rng);
    action[1] = u(rng);
    (void)env->Step(action, &r);
    if (r.truncated) (void)env->Reset();
  }
  return steps / Seconds(start);
}

int Main(int argc, char** argv) {
  int64_t steps = 1000000;
  int runs = 3;
  std::string curve_path = "ppo_bench_curve.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoll(argv[i + 1]);
    if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--curve")) curve_path = argv[i + 1];
  }
  auto config = LoadShippedConfig("reacher");
  if (!config.ok()) {
    std::fprintf(stderr, "%s\n", config.status().ToString().c_str());
    return 1;
  }
  std::ofstream curve(curve_path);
  curve << "run,env_steps,mean_oracle_return\n";
  std::vector<double> walls, rates, bare_rates, finals;
  OracleRewardSource reward(*FindTask("reacher"));
  for (int run = 0; run < runs; ++run) {
    bare_rates.push_back(BareStepRate(std::min<int64_t>(steps, 300000)));
    TrainerOptions o;
    o.env = "reacher";
    o.seed = static_cast<uint64_t>(run);
    o.ppo = config->ppo;
    o.total_steps = steps;
    auto trainer = std::move(PpoTrainer::Create(o, EnvFactory(o.env), &reward)).value();
    UpdateLog log;
    double last = 0;
    const auto start = Clock::now();
    while (!trainer->done()) {
      if (!trainer->Iterate(&log).ok()) return 1;
      if (!log.episodes.empty()) {
        double sum = 0;
        for (const auto& e : log.episodes) sum += e.oracle_return;
        last = sum / log.episodes.size();
        curve << run << "," << log.global_step << "," << last << "\n";
      }
    }
    const double wall = Seconds(start);
    walls.push_back(wall);
    rates.push_back(trainer->global_step() / wall);
    finals.push_back(last);
    std::printf(
        "run %d: %lld steps in %.2f s (%.0f steps/s), bare env %.0f steps/s, final "
        "training-episode oracle return %.2f\n",
        run, static_cast<long long>(trainer->global_step()), wall, rates.back(), bare_rates.back(),
        last);
  }
  std::printf(
      "median over %d runs: PPO %.2f s for %lld steps = %.0f steps/s; bare env %.0f "
      "steps/s; PPO / bare = %.2f; final return %.2f\n",
      runs, Median(walls), static_cast<long long>(steps), Median(rates), Median(bare_rates),
      Median(rates) / Median(bare_rates), Median(finals));
  return 0;
}

}  // namespace
}  // namespace clrvis

int main(int argc, char** argv) { return clrvis::Main(argc, argv); }
