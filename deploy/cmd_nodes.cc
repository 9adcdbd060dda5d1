// The node subcommands: `clrvis embedder --config FILE`, `clrvis labeler --config FILE`. Each runs until SIGINT or SIGTERM,
// then tears down cleanly (no processes or /dev/shm files left).
#include <csignal>
#include <iostream>

#include "deploy/cli.h"
#include "deploy/run_config.h"
#include "embedder/embedder_node.h"
#include "labeler/labeler_node.h"

namespace clrvis::cli {
namespace {

std::atomic<bool> stop_requested{false};
void OnSignal(int) { stop_requested.store(true); }

struct NodeArgs {
  std::string config;
  int domain = -1;         // overrides dds.domain_id
  std::string partition;   // DDS partition (runs sharing a domain)
  uint64_t seed = 0;
};

dds::ParticipantOptions DdsOptions(const RunConfig& config, const NodeArgs& args,
                                  const std::string& name) {
  dds::ParticipantOptions o;
  o.profile_file = config.dds.profile_file;
  o.profile_name = config.dds.profile;
  o.domain_id = args.domain >= 0 ? args.domain : config.dds.domain_id;
  o.partition = args.partition;
  o.name = name;
  return o;
}

int RunEmbedder(const NodeArgs& args) {
  auto config = LoadRunConfig(args.config);
  if (!config.ok()) {
    std::cerr << "clrvis embedder: " << config.status().ToString() << "\n";
    return 2;
  }
  EmbedderNodeOptions options;
  options.env = config->env.name;
  options.config = config->embedder;
  options.seed = args.seed;
  options.dds = DdsOptions(*config, args, "embedder");
  auto node = EmbedderNode::Create(options);
  if (!node.ok()) {
    std::cerr << "clrvis embedder: " << node.status().ToString() << "\n";
    return 1;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::cout << "embedder: running on domain " << options.dds.domain_id << " (" << options.env
            << ")" << std::endl;
  const Status s = (*node)->Run(&stop_requested);
  std::cout << "embedder: stopping after " << (*node)->maps_published() << " map(s)" << std::endl;
  if (!s.ok()) {
    std::cerr << "clrvis embedder: " << s.ToString() << "\n";
    return 1;
  }
  return 0;
}

int RunLabeler(const NodeArgs& args) {
  auto config = LoadRunConfig(args.config);
  if (!config.ok()) {
    std::cerr << "clrvis labeler: " << config.status().ToString() << "\n";
    return 2;
  }
  LabelerNodeOptions options;
  options.config = config->labeler;
  options.seed = args.seed;
  options.labeler_id = config->labeler.kind + "-0";
  options.env = config->env.name;
  options.dds = DdsOptions(*config, args, "labeler");
  auto node = LabelerNode::Create(options);
  if (!node.ok()) {
    std::cerr << "clrvis labeler: " << node.status().ToString() << "\n";
    return 1;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::cout << "labeler: " << options.config.kind << " labeler running on domain "
            << options.dds.domain_id << std::endl;
  if (!(*node)->url().empty()) {
    std::cout << "labeler: the labeling page is at " << (*node)->url() << std::endl;
  }
  const Status s = (*node)->Run(&stop_requested);
  std::cout << "labeler: stopping after " << (*node)->answered() << " round(s)" << std::endl;
  if (!s.ok()) {
    std::cerr << "clrvis labeler: " << s.ToString() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void AddNodeCommands(CLI::App* app) {
  auto args = std::make_shared<NodeArgs>();
  auto* cmd = app->add_subcommand(
      "embedder", "Run the embedder node: LabelFrames and RewardModelWeights in, StateMap out");
  cmd->add_option("--config", args->config, "run config (deploy/configs/ENV.yaml)")->required();
  cmd->add_option("--domain", args->domain, "DDS domain (overrides dds.domain_id)");
  cmd->add_option("--partition", args->partition, "DDS partition");
  cmd->add_option("--seed", args->seed, "seed of the encoder")->capture_default_str();
  cmd->callback([args] { ExitCode() = RunEmbedder(*args); });

  auto labeler_args = std::make_shared<NodeArgs>();
  auto* labeler = app->add_subcommand(
      "labeler", "Run a labeler node (labeler.kind: simulated | drlhp | human): StateMap and "
                 "LabelFrames in, ClusterRanking or Comparisons out");
  labeler->add_option("--config", labeler_args->config, "run config")->required();
  labeler->add_option("--domain", labeler_args->domain, "DDS domain (overrides dds.domain_id)");
  labeler->add_option("--partition", labeler_args->partition, "DDS partition");
  labeler->add_option("--seed", labeler_args->seed, "seed of DRLHP's pair draws")
      ->capture_default_str();
  labeler->callback([labeler_args] { ExitCode() = RunLabeler(*labeler_args); });
}

}  // namespace clrvis::cli
