// `clrvis tsne IN OUT`: t-SNE of a points-by-dimensions array (.npy float32/float64 or CSV) to
// a 2-column array, with the embedder's implementation; `--kl-of EMB` instead prints the exact
// KL(P || Q) of a given embedding under IN's affinities (to compare with other tools).
#include <iostream>

#include "deploy/cli/cli.h"
#include "embedder/npy.h"
#include "embedder/tsne.h"

namespace clrvis::cli {
namespace {

struct TsneArgs {
  std::string in, out, kl_of;
  TsneConfig config;
  bool random_init = false;
  bool float64 = false;
  bool quiet = false;
};

int RunTsneCommand(TsneArgs args) {
  auto x = ReadMatrix(args.in);
  if (!x.ok()) return Fail("tsne", x.status(), 2);
  if (!args.kl_of.empty()) {
    auto embedding = ReadMatrix(args.kl_of);
    if (!embedding.ok()) return Fail("tsne", embedding.status(), 2);
    if (embedding->rows() != x->rows() || embedding->cols() != 2) {
      return Fail("tsne",
                  InvalidArgument("'" + args.kl_of + "' is " + std::to_string(embedding->rows()) +
                                  "x" + std::to_string(embedding->cols()) + ", expected " +
                                  std::to_string(x->rows()) + "x2"),
                  2);
    }
    auto p = ComputeAffinities(*x, args.config.perplexity);
    if (!p.ok()) return Fail("tsne", p.status(), 2);
    std::cout.precision(6);
    std::cout << KlDivergence(*p, *embedding) << "\n";
    return 0;
  }
  args.config.pca_init = !args.random_init;
  if (Status s = args.config.Validate("command line", static_cast<int>(x->rows())); !s.ok()) {
    return Fail("tsne", s, 2);
  }
  auto result = RunTsne(*x, args.config, [&](int it) {
    if (!args.quiet && it % 250 == 0) std::cerr << "t-SNE: iteration " << it << "\n";
  });
  if (!result.ok()) return Fail("tsne", result.status(), 2);
  if (Status s = WriteMatrix(args.out, result->embedding, args.float64); !s.ok())
    return Fail("tsne", s, 1);
  std::cout << "t-SNE: " << x->rows() << " points x " << x->cols() << " dims, perplexity "
            << args.config.perplexity << ", " << args.config.iterations << " iterations: KL "
            << result->kl_divergence << " in " << result->seconds << " s -> " << args.out << "\n";
  return 0;
}

}  // namespace

void AddTsneCommand(CLI::App* app) {
  auto args = std::make_shared<TsneArgs>();
  auto* cmd = app->add_subcommand(
      "tsne", "t-SNE of an array (.npy float32/float64 or CSV, points x dims) to 2-D");
  cmd->add_option("IN", args->in, "input array")->required();
  cmd->add_option("OUT", args->out, "output N x 2 array (.npy or .csv)");
  cmd->add_option("--perplexity", args->config.perplexity, "perplexity")->capture_default_str();
  cmd->add_option("--seed", args->config.seed, "seed (random init only)")->capture_default_str();
  cmd->add_option("--iterations", args->config.iterations, "total iterations")
      ->capture_default_str();
  cmd->add_option("--exaggeration-iterations", args->config.exaggeration_iterations,
                  "iterations of early exaggeration")
      ->capture_default_str();
  cmd->add_option("--grid-min-points", args->config.grid_min_points,
                  "maps of this many points or more sum the repulsion on a grid (O(N)); a "
                  "larger number keeps the exact O(N^2) sum")
      ->capture_default_str();
  cmd->add_option("--learning-rate", args->config.learning_rate, "0 = auto (sklearn)")
      ->capture_default_str();
  cmd->add_flag("--random-init", args->random_init, "random instead of PCA initialisation");
  cmd->add_flag("--float64", args->float64, "write float64 .npy");
  cmd->add_flag("--quiet", args->quiet, "no progress lines");
  cmd->add_option("--kl-of", args->kl_of, "print KL(P||Q) of this N x 2 embedding and exit");
  cmd->callback([args] {
    if (args->out.empty() && args->kl_of.empty()) {
      std::cerr << "clrvis tsne: OUT is required (or --kl-of)\n";
      ExitCode() = 2;
      return;
    }
    ExitCode() = RunTsneCommand(*args);
  });
}

}  // namespace clrvis::cli
