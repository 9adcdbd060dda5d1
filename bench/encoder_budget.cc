// The contrastive encoder's budget, chosen by measurement (issue 35): the recorded rounds of
// real runs (captures of `clrvis record`, every round's LabelFrames, SampleRequests and
// RewardModelWeights) mapped again, round after round as the embedder would (the encoder
// fine-tuned across rounds, each round's map joining the reward model its request names), with
// each budget of encoder steps; at the rounds asked for, the encoder's training seconds and the
// map's quality: the neighbour reward gap ratio (embedder/map_quality.h, lower is better) and
// the fraction of the comparisons the simulated human's ranking of that map implies that the
// oracle agrees with (labeler/ranking_agreement.h: what the reward model is fitted on). Then,
// per budget and round, the mean and spread over the captures of each environment.
//
//   encoder_budget --config deploy/configs/reacher.yaml CAPTURE[:SEED] ...
//       [--rounds 0,3,7] [--budgets 100,50,25,10,100/25] [--threads T]
//
// A budget "A/B" trains A steps in round 0 and B in every round after (embedder.encoder.steps
// and later_steps). SEED is the run's seed
// offset (`clrvis run --seed`, 0 by default): the embedder's maps draw from env.seed + SEED, so
// today's budget then rebuilds the captured maps (said per round: "same map").
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/dds/captured_rounds.h"
#include "core/dds/weights_msg.h"
#include "core/image.h"
#include "core/nn/reward_net.h"
#include "core/task_spec.h"
#include "core/thread_pool.h"
#include "deploy/run/run_config.h"
#include "embedder/map_builder.h"
#include "embedder/map_quality.h"
#include "labeler/ranking_agreement.h"
#include "labeler/simulated_human.h"

namespace clrvis {
namespace {

struct Budget {
  std::string name;
  int first = 100, later = 100;  // steps in round 0, in every round after
};

StatusOr<Budget> ParseBudget(const std::string& text) {
  Budget b;
  b.name = text;
  const size_t slash = text.find('/');
  char* end = nullptr;
  b.first = static_cast<int>(std::strtol(text.c_str(), &end, 10));
  b.later = slash == std::string::npos
                ? b.first
                : static_cast<int>(std::strtol(text.c_str() + slash + 1, nullptr, 10));
  if (b.first < 0 || b.later < 0 || end == text.c_str()) {
    return InvalidArgument("--budgets: '" + text + "' is not STEPS or FIRST/LATER");
  }
  return b;
}

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

struct Measure {
  double train_s = 0, gap_ratio = 0, agreement = 0;
  bool same_map = false;
};

// A captured round, decoded once for every budget: its frames in state-id order, their oracle
// rewards, the reward model's block the round's map joins (none before the first model), and the
// map the run published (if captured).
struct Round {
  uint32_t round = 0;
  std::vector<uint64_t> ids;
  std::vector<Image> images;
  std::vector<double> oracle;
  std::optional<Eigen::MatrixXd> reward_block;
  std::optional<msg::StateMap> map;
};

// The rounds of `run` up to `last`, each whole (every frame its request wanted, each of
// `obs_dim` values and a decodable image).
StatusOr<std::vector<Round>> PrepareRounds(const dds::CapturedRun& run, int obs_dim,
                                           uint32_t last) {
  std::vector<Round> rounds;
  for (const auto& [number, captured] : run.rounds) {
    if (number > last) break;
    const std::string what = "round " + std::to_string(number);
    if (!captured.request || captured.frames.size() != captured.request->states_wanted()) {
      return InvalidArgument(
          what + " has no request, or the capture missed some of its frames (" +
          std::to_string(captured.frames.size()) + " of " +
          std::to_string(captured.request ? captured.request->states_wanted() : 0) + ")");
    }
    Round r;
    r.round = number;
    r.map = captured.map;
    Eigen::MatrixXd states(obs_dim, static_cast<Eigen::Index>(captured.frames.size()));
    for (const auto& [id, frame] : captured.frames) {
      if (frame.state().size() != static_cast<size_t>(obs_dim)) {
        return InvalidArgument(what + ": state " + std::to_string(id) + " has " +
                               std::to_string(frame.state().size()) + " values, not " +
                               std::to_string(obs_dim));
      }
      CLRVIS_ASSIGN_OR_RETURN(Image image, DecodePng(frame.image_png()));
      for (int d = 0; d < obs_dim; ++d) {
        states(d, static_cast<Eigen::Index>(r.ids.size())) = frame.state()[d];
      }
      r.images.push_back(std::move(image));
      r.oracle.push_back(frame.oracle_reward());
      r.ids.push_back(id);
    }
    const uint64_t version = captured.request->reward_model_version();
    if (version > 0) {
      const auto weights = run.reward_models.find(version);
      if (weights == run.reward_models.end()) {
        return NotFound(what + "'s reward model v" + std::to_string(version) +
                        " is not in the capture");
      }
      CLRVIS_ASSIGN_OR_RETURN(const RewardNetWeights w, FromMessage(weights->second));
      CLRVIS_ASSIGN_OR_RETURN(auto model, RewardNet::FromWeights(w));
      nn::MatX<float> embedding;
      model->Embed(states.cast<float>(), &embedding);
      r.reward_block = embedding.cast<double>();
    }
    rounds.push_back(std::move(r));
  }
  return rounds;
}

// Whether `xy` (N x 2) is the map the run published for these states.
bool SameMap(const std::optional<msg::StateMap>& published, const std::vector<uint64_t>& ids,
             const Eigen::MatrixXd& xy) {
  if (!published || published->xy().size() != 2 * ids.size()) return false;
  for (size_t i = 0; i < ids.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    if (published->state_ids()[i] != ids[i] ||
        published->xy()[2 * i] != static_cast<float>(xy(row, 0)) ||
        published->xy()[2 * i + 1] != static_cast<float>(xy(row, 1))) {
      return false;
    }
  }
  return true;
}

// The rounds mapped one after another with `budget` (the encoder fine-tuned across them); the
// measures of the rounds in `at`.
StatusOr<std::map<uint32_t, Measure>> Study(const std::vector<Round>& rounds,
                                            const RunConfig& config, uint64_t seed,
                                            const Budget& budget, const std::set<uint32_t>& at,
                                            ThreadPool* pool) {
  MapConfig map_config = config.embedder.map;
  map_config.encoder.steps = budget.first;
  map_config.encoder.later_steps = budget.later;
  MapBuilder builder(100, map_config, seed, pool);
  std::map<uint32_t, Measure> measures;
  for (const Round& r : rounds) {
    CLRVIS_ASSIGN_OR_RETURN(
        MapResult map,
        builder.Build(r.round, r.images, r.reward_block ? &*r.reward_block : nullptr));
    if (at.count(r.round) == 0) continue;
    Measure m;
    m.train_s = map.seconds.train;
    m.gap_ratio = NeighbourRewardGap(map.xy, r.oracle, 10).ratio;
    std::vector<MapPoint> points;
    std::map<uint64_t, double> reward_of;
    for (size_t i = 0; i < r.ids.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      points.push_back({r.ids[i], map.xy(row, 0), map.xy(row, 1), r.oracle[i]});
      reward_of[r.ids[i]] = r.oracle[i];
    }
    CLRVIS_ASSIGN_OR_RETURN(
        const ClusterRanking ranking,
        SimulatedHumanRanking(points, config.labeler.simulated_human, r.round, "study"));
    CLRVIS_ASSIGN_OR_RETURN(
        m.agreement, OracleAgreement(ranking, [&](uint64_t id) { return reward_of.at(id); }));
    m.same_map = SameMap(r.map, r.ids, map.xy);
    std::printf(
        "  %-8s round %u: %zu frames, train %.2f s (%d steps), gap ratio %.4f, oracle "
        "agrees with %.4f of %lld implied comparisons%s\n",
        budget.name.c_str(), r.round, r.ids.size(), m.train_s, map_config.encoder.StepsOf(r.round),
        m.gap_ratio, m.agreement, static_cast<long long>(ranking.NumImpliedComparisons()),
        m.same_map ? " (same map as the run's)" : "");
    std::fflush(stdout);
    measures[r.round] = m;
  }
  for (uint32_t round : at) {
    if (measures.count(round) == 0) {
      return NotFound("the capture has no round " + std::to_string(round));
    }
  }
  return measures;
}

struct Spread {
  double mean = 0, sd = 0;
};
Spread SpreadOf(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / static_cast<double>(v.size() - 1)) : 0;
  return s;
}

int Main(int argc, char** argv) {
  std::string config_path, rounds_text = "0,3,7", budgets_text = "100,50,25,10,100/25";
  int threads = 2;
  std::vector<std::pair<std::string, uint64_t>> captures;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      std::printf(
          "encoder_budget --config FILE CAPTURE[:SEED] ... [--rounds 0,3,7] "
          "[--budgets 100,50,25,10,100/25] [--threads 2]\n");
      return 0;
    } else if (a == "--config" && has_value) {
      config_path = argv[++i];
    } else if (a == "--rounds" && has_value) {
      rounds_text = argv[++i];
    } else if (a == "--budgets" && has_value) {
      budgets_text = argv[++i];
    } else if (a == "--threads" && has_value) {
      threads = std::atoi(argv[++i]);
    } else if (a.rfind("--", 0) == 0) {
      std::fprintf(stderr, "encoder_budget: unknown option '%s' (--help)\n", a.c_str());
      return 2;
    } else {
      const size_t colon = a.rfind(':');
      captures.emplace_back(
          a.substr(0, colon),
          colon == std::string::npos ? 0 : std::strtoull(a.c_str() + colon + 1, nullptr, 10));
    }
  }
  if (config_path.empty() || captures.empty()) {
    std::fprintf(stderr, "encoder_budget: give --config FILE and at least one capture (--help)\n");
    return 2;
  }
  auto config = LoadRunConfig(config_path);
  if (!config.ok()) {
    std::fprintf(stderr, "encoder_budget: %s\n", config.status().ToString().c_str());
    return 2;
  }
  auto task = FindTask(config->env.name);
  if (!task.ok()) {
    std::fprintf(stderr, "encoder_budget: %s\n", task.status().ToString().c_str());
    return 2;
  }
  std::set<uint32_t> at;
  for (const std::string& r : Split(rounds_text)) {
    char* end = nullptr;
    const unsigned long round = std::strtoul(r.c_str(), &end, 10);
    if (end == r.c_str() || *end != '\0' || round > 1000000) {
      std::fprintf(stderr, "encoder_budget: --rounds: '%s' is not a round\n", r.c_str());
      return 2;
    }
    at.insert(static_cast<uint32_t>(round));
  }
  if (at.empty()) {
    std::fprintf(stderr, "encoder_budget: --rounds: no round\n");
    return 2;
  }
  std::vector<Budget> budgets;
  for (const std::string& b : Split(budgets_text)) {
    auto budget = ParseBudget(b);
    if (!budget.ok()) {
      std::fprintf(stderr, "encoder_budget: %s\n", budget.status().ToString().c_str());
      return 2;
    }
    budgets.push_back(*budget);
  }
  ThreadPool pool(threads);
  // budget -> round -> one measure per capture
  std::map<std::string, std::map<uint32_t, std::vector<Measure>>> all;
  for (const auto& [path, seed_offset] : captures) {
    auto run = dds::ReadCapturedRun(path);
    if (!run.ok()) {
      std::fprintf(stderr, "encoder_budget: %s\n", run.status().ToString().c_str());
      return 1;
    }
    std::printf("%s (seed %llu): %zu rounds\n", path.c_str(),
                static_cast<unsigned long long>(config->env.seed + seed_offset),
                run->rounds.size());
    auto rounds = PrepareRounds(*run, task.value()->obs_dim, *at.rbegin());
    if (!rounds.ok()) {
      std::fprintf(stderr, "encoder_budget: %s: %s\n", path.c_str(),
                   rounds.status().ToString().c_str());
      return 1;
    }
    for (const Budget& budget : budgets) {
      auto measures = Study(*rounds, *config, config->env.seed + seed_offset, budget, at, &pool);
      if (!measures.ok()) {
        std::fprintf(stderr, "encoder_budget: %s: %s\n", path.c_str(),
                     measures.status().ToString().c_str());
        return 1;
      }
      for (const auto& [round, m] : *measures) all[budget.name][round].push_back(m);
    }
  }
  std::printf("\n%s, %zu capture(s), %d thread(s): mean ± sd over the captures\n\n",
              config->env.name.c_str(), captures.size(), pool.threads());
  std::printf("| budget | round | encoder train s | gap ratio | oracle agreement |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const Budget& budget : budgets) {
    for (const auto& [round, ms] : all[budget.name]) {
      std::vector<double> train, gap, agree;
      for (const Measure& m : ms) {
        train.push_back(m.train_s);
        gap.push_back(m.gap_ratio);
        agree.push_back(m.agreement);
      }
      const Spread t = SpreadOf(train), g = SpreadOf(gap), a = SpreadOf(agree);
      std::printf("| %s | %u | %.2f ± %.2f | %.4f ± %.4f | %.4f ± %.4f |\n", budget.name.c_str(),
                  round, t.mean, t.sd, g.mean, g.sd, a.mean, a.sd);
    }
  }
  return 0;
}

}  // namespace
}  // namespace clrvis

int main(int argc, char** argv) { return clrvis::Main(argc, argv); }
