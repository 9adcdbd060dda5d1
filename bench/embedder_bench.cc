// A full embedder round on 2000 Reacher frames, timed stage by stage, and how well each map
// groups oracle reward: the mean |r_i - r_j| between a point and its 10 map neighbours (lower
// is better), against a random map, for the four combinations of the contrastive block and the
// reward block. The reward block is the penultimate layer of a reward model fitted on 1000
// DRLHP comparisons of these states (oracle-labelled), the way a first round would give one.
// With --threads T the encoder and the reward fit run on a pool of T threads (the same maps and
// model, bit for bit, as on one: the printed gaps and losses say so).
//   embedder_bench [--frames N] [--steps S] [--crop C] [--threads T] [--only-first]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "actors/renderer.h"
#include "core/thread_pool.h"
#include "embedder/map_builder.h"
#include "embedder/map_quality.h"
#include "labeler/drlhp.h"
#include "learner/reward_learning.h"

namespace clrvis {
namespace {

int Main(int argc, char** argv) {
  int n = 2000, steps = EncoderConfig{}.steps, crop = EncoderConfig{}.crop, threads = 1;
  bool only_first = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--only-first")) only_first = true;
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--frames")) n = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--crop")) crop = std::atoi(argv[i + 1]);
  }
  // frames and states of random-policy episodes
  auto env = std::move(Env::Create("reacher")).value();
  auto renderer = std::move(Renderer::Create(env->model(), 100, 100, "label")).value();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Image> frames(n);
  std::vector<double> reward(n);
  Eigen::MatrixXd states(env->obs_dim(), n);
  (void)env->Reset(1);
  for (int i = 0; i < n; ++i) {
    double a[2] = {u(rng), u(rng)};
    StepResult r;
    (void)env->Step(a, &r);
    if (r.truncated) (void)env->Reset();
    (void)renderer->Render(env->data(), &frames[i]);
    reward[i] = env->OracleReward();
    states.col(i) = Eigen::Map<const Eigen::VectorXd>(env->obs(), env->obs_dim());
  }
  // a reward model from 1000 DRLHP comparisons of these states
  auto dataset = std::move(ComparisonDataset::Open("", env->obs_dim())).value();
  std::vector<uint64_t> ids(n);
  std::vector<LabeledState> labeled;
  for (int i = 0; i < n; ++i) {
    ids[i] = static_cast<uint64_t>(i);
    labeled.push_back({ids[i], reward[i]});
  }
  (void)dataset->AddStates(ids, states);
  (void)dataset->AddComparisons(*DrlhpLabel(labeled, 1000, {}, 3.0, 0, "bench", &rng));
  ThreadPool pool(threads);
  RewardModel model(env->obs_dim(), RewardModelConfig{}, 1);
  model.set_pool(&pool);
  RewardFitter fitter(&model, dataset.get(), 500, 2);
  const auto fit_start = std::chrono::steady_clock::now();
  auto fit = fitter.Fit(500);
  std::printf("threads %d: reward fit of 500 steps (batch 500) %.2f s, loss %.6f -> %.6f\n",
              pool.threads(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count(),
              fit.ok() ? fit->first_loss : 0.0, fit.ok() ? fit->last_loss : 0.0);
  nn::MatX<float> reward_features;
  model.Embed(states.cast<float>(), &reward_features);
  const Eigen::MatrixXd reward_block = reward_features.cast<double>();

  Eigen::MatrixXd random_xy(n, 2);
  for (int i = 0; i < n; ++i) random_xy.row(i) << u(rng), u(rng);
  std::printf("random map: neighbour reward gap %.4f\n",
              NeighbourRewardGap(random_xy, reward, 10).neighbours);
  struct Variant {
    const char* name;
    bool contrastive, reward;
  };
  std::printf("encoder: %d steps, crop %d\n", steps, crop);
  for (const Variant& v :
       {Variant{"contrastive + reward", true, true}, Variant{"contrastive only", true, false},
        Variant{"reward only", false, true}}) {
    MapConfig config;
    config.encoder.steps = steps;
    config.encoder.crop = crop;
    config.use_contrastive = v.contrastive;
    config.use_reward = v.reward;
    MapBuilder builder(100, config, 3, &pool);
    const auto start = std::chrono::steady_clock::now();
    auto map = builder.Build(0, frames, &reward_block);
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!map.ok()) {
      std::fprintf(stderr, "%s\n", map.status().ToString().c_str());
      return 1;
    }
    std::printf(
        "%-22s round %.2f s (train %.2f [%d steps, loss %.3f -> %.3f], embed %.2f, "
        "pca %.3f, tsne %.2f); neighbour reward gap %.4f\n",
        v.name, total, map->seconds.train, map->encoder.steps, map->encoder.first_loss,
        map->encoder.last_loss, map->seconds.embed, map->seconds.pca, map->seconds.tsne,
        NeighbourRewardGap(map->xy, reward, 10).neighbours);
    if (only_first) break;
  }
  return 0;
}

}  // namespace
}  // namespace clrvis

int main(int argc, char** argv) { return clrvis::Main(argc, argv); }
