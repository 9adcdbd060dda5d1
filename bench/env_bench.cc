// Env stepping next to a bare mj_step loop of the same model (same frame skip, same actions,
// same reset cadence), and offscreen rendering at 100x100, per environment.
// The figure of merit is the ratio EnvStep / BareMjStep within one run (see RESULTS.md).
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>
#include <vector>

#include "actors/env.h"
#include "actors/renderer.h"

namespace clrvis {
namespace {

const char* EnvName(int index) { return AllEnvSpecs()[index].name.c_str(); }

std::vector<double> ActionTable(int act_dim, int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> table(static_cast<size_t>(act_dim) * n);
  for (auto& a : table) a = u(rng);
  return table;
}

constexpr int kActions = 1024;

// the baseline: the model's physics alone, no observation, reward or checks
void BM_BareMjStep(benchmark::State& state) {
  const EnvSpec& spec = AllEnvSpecs()[state.range(0)];
  auto model = LoadModel(spec, "");
  if (!model.ok()) {
    state.SkipWithError(model.status().ToString().c_str());
    return;
  }
  mjModel* m = *model;
  mjData* d = mj_makeData(m);
  const auto actions = ActionTable(spec.act_dim, kActions);
  int t = 0, k = 0;
  for (auto _ : state) {
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = actions[k * spec.act_dim + i];
    for (int s = 0; s < spec.frame_skip; ++s) mj_step(m, d);
    k = (k + 1) % kActions;
    if (++t == spec.episode_length) {
      mj_resetData(m, d);
      t = 0;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(spec.name);
  mj_deleteData(d);
  mj_deleteModel(m);
}

void BM_EnvStep(benchmark::State& state) {
  auto env = Env::Create(EnvName(state.range(0)));
  if (!env.ok()) {
    state.SkipWithError(env.status().ToString().c_str());
    return;
  }
  Env& e = **env;
  const auto actions = ActionTable(e.act_dim(), kActions);
  (void)e.Reset(0);
  int k = 0;
  StepResult r;
  for (auto _ : state) {
    if (!e.Step(&actions[k * e.act_dim()], &r).ok()) {
      state.SkipWithError("step failed");
      break;
    }
    k = (k + 1) % kActions;
    if (r.truncated) (void)e.Reset();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(e.spec().name);
}

// Both loops interleaved in blocks of one episode, so machine-load drift hits both alike;
// reports each rate and env/bare, the figure of merit (goal >= 0.85).
void BM_EnvVsBare(benchmark::State& state) {
  const EnvSpec& spec = AllEnvSpecs()[state.range(0)];
  auto env = Env::Create(spec.name);
  auto model = LoadModel(spec, "");
  if (!env.ok() || !model.ok()) {
    state.SkipWithError("cannot load the model");
    return;
  }
  Env& e = **env;
  mjModel* m = *model;
  mjData* d = mj_makeData(m);
  const auto actions = ActionTable(spec.act_dim, kActions);
  using Clock = std::chrono::steady_clock;
  double bare_s = 0, env_s = 0;
  int64_t steps = 0;
  StepResult r;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    mj_resetData(m, d);
    for (int t = 0; t < spec.episode_length; ++t) {
      const double* a = &actions[(t % kActions) * spec.act_dim];
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = a[i];
      for (int k = 0; k < spec.frame_skip; ++k) mj_step(m, d);
    }
    const auto t1 = Clock::now();
    (void)e.Reset();
    for (int t = 0; t < spec.episode_length; ++t) {
      (void)e.Step(&actions[(t % kActions) * spec.act_dim], &r);
    }
    const auto t2 = Clock::now();
    bare_s += std::chrono::duration<double>(t1 - t0).count();
    env_s += std::chrono::duration<double>(t2 - t1).count();
    steps += spec.episode_length;
  }
  state.counters["bare_steps_per_s"] = steps / bare_s;
  state.counters["env_steps_per_s"] = steps / env_s;
  state.counters["env_over_bare"] = bare_s / env_s;
  state.SetLabel(spec.name);
  mj_deleteData(d);
  mj_deleteModel(m);
}

void BM_Render100(benchmark::State& state) {
  auto env = Env::Create(EnvName(state.range(0)));
  auto renderer = Renderer::Create((*env)->model(), 100, 100, (*env)->spec().camera);
  if (!renderer.ok()) {
    state.SkipWithError(renderer.status().ToString().c_str());
    return;
  }
  Env& e = **env;
  (void)e.Reset(0);
  const auto actions = ActionTable(e.act_dim(), kActions);
  Image image;
  int k = 0;
  StepResult r;
  for (auto _ : state) {
    // a new state each frame, stepped outside the timing
    state.PauseTiming();
    (void)e.Step(&actions[k * e.act_dim()], &r);
    if (r.truncated) (void)e.Reset();
    k = (k + 1) % kActions;
    state.ResumeTiming();
    if (!(*renderer)->Render(e.data(), &image).ok()) {
      state.SkipWithError("render failed");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(e.spec().name);
}

void BM_EncodePng100(benchmark::State& state) {
  auto env = Env::Create(EnvName(state.range(0)));
  auto renderer = Renderer::Create((*env)->model(), 100, 100, (*env)->spec().camera);
  (void)(*env)->Reset(0);
  Image image;
  (void)(*renderer)->Render((*env)->data(), &image);
  size_t bytes = 0;
  for (auto _ : state) {
    auto png = EncodePng(image);
    bytes = png->size();
    benchmark::DoNotOptimize(png);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["png_bytes"] = static_cast<double>(bytes);
  state.SetLabel((*env)->spec().name);
}

BENCHMARK(BM_BareMjStep)->DenseRange(0, 2);
BENCHMARK(BM_EnvStep)->DenseRange(0, 2);
BENCHMARK(BM_EnvVsBare)->DenseRange(0, 2);
BENCHMARK(BM_Render100)->DenseRange(0, 2);
BENCHMARK(BM_EncodePng100)->DenseRange(0, 2);

}  // namespace
}  // namespace clrvis

BENCHMARK_MAIN();
