// The node subcommands: `clrvis actor|learner|embedder|labeler --config FILE`. Each runs one
// node until it is done (the learner, at the end of the run) or until SIGINT/SIGTERM, then
// tears down cleanly (no /dev/shm files left). Exit codes: 0 done or stopped, 1 runtime
// failure, 2 bad config.
#include <csignal>
#include <functional>
#include <iostream>

#include "actors/actor_node.h"
#include "deploy/cli.h"
#include "deploy/run_config.h"
#include "embedder/embedder_node.h"
#include "labeler/labeler_node.h"
#include "learner/learner_node.h"

namespace clrvis::cli {
namespace {

std::atomic<bool> stop_requested{false};
void OnSignal(int) { stop_requested.store(true); }

struct NodeArgs {
  std::string config;
  int domain = -1;         // overrides dds.domain_id
  std::string partition;   // DDS partition (runs sharing a domain)
  std::vector<std::string> peers;  // override dds.peers
  std::string discovery_server;    // overrides dds.discovery_server
  uint64_t seed = 0;
  // learner (and the embedder's --map-dir)
  std::string run_dir, map_dir;
  bool resume = false;
  // actor
  std::string actor_id = "actor-0";
  int actor_index = 0;
  int envs = -1;           // overrides actors.envs
};

dds::ParticipantOptions DdsOptions(const RunConfig& config, const NodeArgs& args,
                                   const std::string& name) {
  dds::ParticipantOptions o;
  o.profile_file = config.dds.profile_file;
  o.profile_name = config.dds.profile;
  o.domain_id = args.domain >= 0 ? args.domain : config.dds.domain_id;
  o.partition = args.partition;
  o.name = name;
  o.peers = args.peers.empty() ? config.dds.peers : args.peers;
  o.discovery_server =
      args.discovery_server.empty() ? config.dds.discovery_server : args.discovery_server;
  return o;
}

// Loads the config, builds the node with `make`, runs it with the signal flag, reports.
template <typename Node>
int RunNode(const char* role, const NodeArgs& args,
            const std::function<StatusOr<std::unique_ptr<Node>>(const RunConfig&)>& make,
            const std::function<void(Node&)>& on_start, const std::function<void(Node&)>& on_stop) {
  const std::string command = role;
  auto config = LoadRunConfig(args.config);
  if (!config.ok()) return Fail(command.c_str(), config.status(), 2);
  auto node = make(*config);
  if (!node.ok()) return Fail(command.c_str(), node.status(), 1);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  on_start(**node);
  const Status s = (*node)->Run(&stop_requested);
  on_stop(**node);
  if (!s.ok()) return Fail(command.c_str(), s, 1);
  return 0;
}

int RunEmbedder(const NodeArgs& args) {
  return RunNode<EmbedderNode>(
      "embedder", args,
      [&args](const RunConfig& config) {
        EmbedderNodeOptions o;
        o.env = config.env.name;
        o.config = config.embedder;
        o.seed = config.env.seed + args.seed;
        o.map_dir = args.map_dir;
        o.dds = DdsOptions(config, args, "embedder");
        return EmbedderNode::Create(o);
      },
      [](EmbedderNode&) { std::cout << "embedder: running" << std::endl; },
      [](EmbedderNode& n) {
        std::cout << "embedder: stopping after " << n.maps_published() << " map(s)" << std::endl;
      });
}

int RunLabeler(const NodeArgs& args) {
  return RunNode<LabelerNode>(
      "labeler", args,
      [&args](const RunConfig& config) {
        LabelerNodeOptions o;
        o.config = config.labeler;
        o.seed = config.env.seed + args.seed;
        o.labeler_id = config.labeler.kind + "-0";
        o.env = config.env.name;
        o.dds = DdsOptions(config, args, "labeler");
        return LabelerNode::Create(o);
      },
      [](LabelerNode& n) {
        std::cout << "labeler: running" << std::endl;
        if (!n.url().empty()) std::cout << "labeler: the labeling page is at " << n.url() << std::endl;
      },
      [](LabelerNode& n) {
        std::cout << "labeler: stopping after " << n.answered() << " round(s)" << std::endl;
      });
}

int RunActor(const NodeArgs& args) {
  return RunNode<ActorNode>(
      "actor", args,
      [&args](const RunConfig& config) {
        ActorNodeOptions o;
        o.env = config.env.name;
        o.model_file = config.env.model_file;
        o.actor_id = args.actor_id;
        o.envs = args.envs > 0 ? args.envs : config.actors.envs;
        o.max_chunk_steps = config.actors.max_chunk_steps;
        o.render = config.render;
        o.seed = config.env.seed * 1000 + static_cast<uint64_t>(args.actor_index) + args.seed;
        o.dds = DdsOptions(config, args, args.actor_id);
        return ActorNode::Create(o);
      },
      [&args](ActorNode&) { std::cout << args.actor_id << ": running" << std::endl; },
      [&args](ActorNode& n) {
        const ActorCounters& c = n.counters();
        if (n.learner_finished()) std::cout << args.actor_id << ": the learner finished the run\n";
        std::cout << args.actor_id << ": stopping after " << c.steps << " steps, " << c.chunks
                  << " chunks, " << c.frames << " frames (" << c.stale_weights << " stale, "
                  << c.malformed_weights << " malformed weights)" << std::endl;
      });
}

int RunLearner(const NodeArgs& args) {
  return RunNode<LearnerNode>(
      "learner", args,
      [&args](const RunConfig& config) {
        LearnerNodeOptions o;
        o.env = config.env.name;
        o.seed = config.env.seed + args.seed;
        o.ppo = config.ppo;
        o.reward_model = config.reward_model;
        o.learner = config.learner;
        o.run_dir = args.run_dir;
        o.resume = args.resume;
        o.human_log = config.labeler.human.log_file;
        o.dds = DdsOptions(config, args, "learner");
        return LearnerNode::Create(o);
      },
      [](LearnerNode& n) {
        std::cout << "learner: running from round " << n.round() << std::endl;
      },
      [](LearnerNode& n) {
        const LearnerCounters& c = n.counters();
        std::cout << "learner: " << (n.finished() ? "finished" : "stopped") << " at round "
                  << n.round() << "; chunks " << c.chunks << " (" << c.stale_chunks
                  << " stale, " << c.malformed_chunks << " malformed), frames " << c.frames
                  << " (" << c.stale_frames << " stale, " << c.malformed_frames
                  << " malformed), feedback " << c.stale_feedback << " stale, "
                  << c.malformed_feedback << " malformed" << std::endl;
      });
}

CLI::App* AddNode(CLI::App* app, const char* name, const char* description,
                  const std::shared_ptr<NodeArgs>& args) {
  auto* cmd = app->add_subcommand(name, description);
  cmd->add_option("--config", args->config, "run config (deploy/configs/ENV.yaml)")->required();
  cmd->add_option("--domain", args->domain, "DDS domain (overrides dds.domain_id)");
  cmd->add_option("--partition", args->partition, "DDS partition of the run");
  cmd->add_option("--peers", args->peers, "hosts to discover by unicast (overrides dds.peers)")
      ->delimiter(',');
  cmd->add_option("--discovery-server", args->discovery_server,
                  "HOST:PORT of a Fast DDS discovery server (overrides dds.discovery_server)");
  cmd->add_option("--seed", args->seed, "added to the config's seed")->capture_default_str();
  return cmd;
}

}  // namespace

void AddNodeCommands(CLI::App* app) {
  auto actor = std::make_shared<NodeArgs>();
  auto* cmd = AddNode(app, "actor",
                      "Run an actor node: PolicyWeights and SampleRequest in, RolloutChunk and "
                      "LabelFrame out",
                      actor);
  cmd->add_option("--id", actor->actor_id, "actor id, unique in the run")->capture_default_str();
  cmd->add_option("--index", actor->actor_index, "actor number (seeds its environments)")
      ->capture_default_str();
  cmd->add_option("--envs", actor->envs, "environments (overrides actors.envs)");
  cmd->callback([actor] { ExitCode() = RunActor(*actor); });

  auto learner = std::make_shared<NodeArgs>();
  cmd = AddNode(app, "learner",
                "Run the learner node (Algorithm 1): rollouts and feedback in, PolicyWeights, "
                "RewardModelWeights and SampleRequest out",
                learner);
  cmd->add_option("--run-dir", learner->run_dir, "where the dataset, checkpoint and logs go")
      ->required();
  cmd->add_flag("--resume", learner->resume, "continue the run in --run-dir from its checkpoint");
  cmd->callback([learner] { ExitCode() = RunLearner(*learner); });

  auto embedder = std::make_shared<NodeArgs>();
  cmd = AddNode(app, "embedder",
                "Run the embedder node: LabelFrames and RewardModelWeights in, StateMap out",
                embedder);
  cmd->add_option("--map-dir", embedder->map_dir,
                  "also write each round's map (with the oracle rewards) to DIR/round_NNN.csv");
  cmd->callback([embedder] { ExitCode() = RunEmbedder(*embedder); });

  auto labeler = std::make_shared<NodeArgs>();
  cmd = AddNode(app, "labeler",
                "Run a labeler node (labeler.kind: simulated | drlhp | human): StateMap and "
                "LabelFrames in, ClusterRanking or Comparisons out",
                labeler);
  cmd->callback([labeler] { ExitCode() = RunLabeler(*labeler); });
}

}  // namespace clrvis::cli
