// The node subcommands: `clrvis actor|learner|embedder|labeler --config FILE`. Each runs one
// node until it is done (the learner, at the end of the run) or until SIGINT/SIGTERM, then
// tears down cleanly (no /dev/shm files left) and, with --status-file, writes its last
// NodeReport there (core/node_report.h). Exit codes: 0 done or stopped, 1 runtime failure,
// 2 bad config.
#include <csignal>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <thread>

#include "actors/actor_node.h"
#include "core/dds/security.h"
#include "deploy/cli/cli.h"
#include "deploy/run/learner_options.h"
#include "deploy/run/run_config.h"
#include "deploy/run/run_folder.h"
#include "deploy/run/supervisor.h"
#include "embedder/embedder_node.h"
#include "labeler/labeler_node.h"
#include "learner/learner_node.h"

namespace clrvis::cli {
namespace {

std::atomic<bool> stop_requested{false};
// how many participants a node other than an actor tries before its discovery stall ends it
constexpr int kNodeTries = 3;
void OnSignal(int) { stop_requested.store(true); }

struct NodeArgs {
  std::string config;
  dds::DdsOverrides dds;
  uint64_t seed = 0;
  std::string status_file;  // where the node's last report goes when it stops
  // learner (and the embedder's --map-dir)
  std::string run_dir, map_dir, checkpoint;
  bool resume = false;
  // actor
  std::string actor_id = "actor-0";
  std::string fault;  // tests only: "never-deliver", "die-mid-sample" (CLRVIS_TEST_FAULTS=1)
};

// A fault switch is for tests: it is refused unless the environment says a test set it (no run
// config can ask for one, so no real run has one by mistake).
constexpr char kTestFaultsVariable[] = "CLRVIS_TEST_FAULTS";
Status CheckFault(const std::string& fault) {
  if (fault.empty()) return Status::Ok();
  if (fault != "never-deliver" && fault != "die-mid-sample") {
    return InvalidArgument("--fault '" + fault +
                           "': the faults are never-deliver and die-mid-sample");
  }
  const char* allowed = std::getenv(kTestFaultsVariable);
  if (allowed == nullptr || std::string(allowed) != "1") {
    return InvalidArgument(std::string("--fault is a switch for tests: set ") +
                           kTestFaultsVariable + "=1 to use it");
  }
  return Status::Ok();
}

// Loads the config, builds the node with `make`, runs it with the signal flag, writes its
// report, says how it ended (as `name`: the role, or the actor's id). A node whose discovery
// stalled (core/dds/peer_watch.h: a role it works with never matched, e.g. a DDS Security
// handshake that never finished) is made again with a new participant after a back-off (2 s,
// 4 s, ... at most 60 s), saying so: `tries` times in all (0: for ever, an actor's way: on
// another host nobody else would start it again), then it exits kExitDiscoveryStalled for the
// supervisor to start it again.
template <typename Node>
int RunNode(const char* role, const std::string& name, const NodeArgs& args, int tries,
            const std::function<StatusOr<std::unique_ptr<Node>>(const RunConfig&, int)>& make,
            const std::function<std::string(const Node&)>& on_stop) {
  auto config = LoadRunConfig(args.config);
  if (!config.ok()) return Fail(role, config.status(), 2);
  const dds::ParticipantOptions dds =
      dds::ParticipantOptionsFor(config->dds, config->security, args.dds, role);
  if (Status s = dds::CheckSecureAcrossHosts(dds, args.dds.insecure); !s.ok()) {
    return Fail(role, s, 2);
  }
  if (!dds.keystore.empty()) {  // a keystore that cannot be used: the user's to fix
    if (Status s = dds::CheckKeystore(dds.keystore, dds.identity); !s.ok()) return Fail(role, s, 2);
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  for (int attempt = 1;; ++attempt) {
    auto node = make(*config, attempt - 1);
    if (!node.ok()) return Fail(role, node.status(), 1);
    std::cout << name << ": running" << std::endl;
    const Status s = (*node)->Run(&stop_requested);
    const bool stalled = dds::IsDiscoveryStall(s) && !stop_requested.load();
    if (stalled && (tries == 0 || attempt < tries)) {
      const int wait_s = dds::BackOffSeconds(attempt);
      std::cout << name << ": " << s.message() << "; starting again with a new participant in "
                << wait_s << " s (attempt " << attempt + 1
                << (tries == 0 ? "" : " of " + std::to_string(tries)) << ")" << std::endl;
      node->reset();  // the participant goes, with its half-done handshakes
      dds::SleepUnless(wait_s, &stop_requested);
      if (stop_requested.load()) return 0;
      continue;
    }
    std::cout << name << ": " << on_stop(**node) << std::endl;
    if (!args.status_file.empty()) {
      if (Status w = WriteReport((*node)->Report(), args.status_file); !w.ok()) {
        return Fail(role, w, 1);
      }
    }
    if (stalled) return Fail(role, s, kExitDiscoveryStalled);
    if (!s.ok()) return Fail(role, s, 1);
    return 0;
  }
}

int RunEmbedder(const NodeArgs& args) {
  return RunNode<EmbedderNode>(
      "embedder", "embedder", args, kNodeTries,
      [&args](const RunConfig& config, int restarts) {
        EmbedderNodeOptions o;
        o.env = config.env.name;
        o.config = config.embedder;
        o.seed = config.env.seed + args.seed;
        o.map_dir = args.map_dir;
        o.checkpoint = args.checkpoint;
        o.positions = !config.labeler.compares();  // DRLHP's pairs need the states only
        o.dds = dds::ParticipantOptionsFor(config.dds, config.security, args.dds, "embedder");
        o.dds.discovery_restarts = restarts;
        return EmbedderNode::Create(o);
      },
      [](const EmbedderNode& n) {
        return "stopping after " + std::to_string(n.maps_published()) + " map(s)";
      });
}

int RunLabeler(const NodeArgs& args) {
  return RunNode<LabelerNode>(
      "labeler", "labeler", args, kNodeTries,
      [&args](const RunConfig& config, int restarts) -> StatusOr<std::unique_ptr<LabelerNode>> {
        LabelerNodeOptions o;
        o.config = config.labeler;
        o.seed = config.env.seed + args.seed;
        o.labeler_id = std::string(LabelerKindName(config.labeler.kind)) + "-0";
        o.env = config.env.name;
        o.dds = dds::ParticipantOptionsFor(config.dds, config.security, args.dds, "labeler");
        o.dds.discovery_restarts = restarts;
        // `clrvis run` gives the token through the environment and shows the address on its
        // own terminal: this process's output is the run's labeler.log
        const char* given = std::getenv(kLabelerTokenVariable);
        if (given != nullptr) o.token = given;
        CLRVIS_ASSIGN_OR_RETURN(auto node, LabelerNode::Create(o));
        if (!node->url().empty() && given == nullptr) {
          std::cout << "labeler: the labeling page is at " << node->url() << std::endl;
        }
        return node;
      },
      [](const LabelerNode& n) {
        return "stopping after " + std::to_string(n.answered()) + " round(s)";
      });
}

int RunActor(const NodeArgs& args) {
  if (Status s = CheckFault(args.fault); !s.ok()) return Fail(args.actor_id.c_str(), s, 2);
  return RunNode<ActorNode>(
      "actor", args.actor_id, args, /*tries=*/0,
      [&args](const RunConfig& config, int restarts) {
        ActorNodeOptions o;
        RolloutWorkerOptions& r = o.rollout;
        r.env = config.env.name;
        r.model_file = config.env.model_file;
        r.actor_id = args.actor_id;
        r.max_chunk_steps = config.actors.max_chunk_steps;
        o.envs = config.actors.envs;
        o.render = config.render;
        o.dds = dds::ParticipantOptionsFor(config.dds, config.security, args.dds, args.actor_id,
                                           "actor");
        o.dds.discovery_restarts = restarts;
        using Fault = ActorLoopOptions::Fault;
        o.fault = args.fault == "never-deliver"    ? Fault::kNeverDeliver
                  : args.fault == "die-mid-sample" ? Fault::kDieMidSample
                                                   : Fault::kNone;
        if (o.fault == Fault::kNeverDeliver) {
          std::cerr << args.actor_id << ": fault never-deliver: takes its slots and sends "
                    << "nothing of them (a test's)" << std::endl;
        } else if (o.fault == Fault::kDieMidSample) {
          std::cerr << args.actor_id << ": fault die-mid-sample: kills itself after its first "
                    << "sampling episode (a test's)" << std::endl;
        }
        return ActorNode::Create(o);
      },
      [](const ActorNode& n) {
        const NodeReport r = n.Report();
        return std::string(n.learner_finished() ? "the learner finished the run; " : "") +
               "stopping after " + std::to_string(*r.Counter("steps")) + " steps, " +
               std::to_string(*r.Counter("chunks")) + " chunks, " +
               std::to_string(*r.Counter("frames")) + " frames (" +
               std::to_string(n.counters().stale_weights) + " stale, " +
               std::to_string(n.counters().malformed_weights) + " malformed weights)";
      });
}

int RunLearner(const NodeArgs& args) {
  return RunNode<LearnerNode>(
      "learner", "learner", args, kNodeTries,
      [&args](const RunConfig& config, int /*restarts: its discovery never stalls*/) {
        LearnerNodeOptions o;
        o.loop = LoopOptionsOf(config, args.seed, args.run_dir);
        o.loop.resume = args.resume;
        o.dds = dds::ParticipantOptionsFor(config.dds, config.security, args.dds, "learner");
        return LearnerNode::Create(o);
      },
      [](const LearnerNode& n) {
        const LearnerCounters& c = n.loop().counters();
        return std::string(n.finished() ? "finished" : "stopped") + " at round " +
               std::to_string(n.loop().round()) + "; chunks " + std::to_string(c.chunks) + " (" +
               std::to_string(c.stale_chunks) + " stale, " + std::to_string(c.malformed_chunks) +
               " malformed), frames " + std::to_string(c.frames) + " (" +
               std::to_string(c.stale_frames) + " stale, " + std::to_string(c.malformed_frames) +
               " malformed), feedback " + std::to_string(c.stale_feedback) + " stale, " +
               std::to_string(c.malformed_feedback) + " malformed";
      });
}

CLI::App* AddNode(CLI::App* app, const char* name, const char* description,
                  const std::shared_ptr<NodeArgs>& args) {
  auto* cmd = app->add_subcommand(name, description);
  cmd->add_option("--config", args->config, "run config (deploy/configs/ENV.yaml)")->required();
  cmd->add_option("--domain", args->dds.domain_id, "DDS domain (overrides dds.domain_id)");
  cmd->add_option("--partition", args->dds.partition, "DDS partition of the run");
  cmd->add_option("--peers", args->dds.peers, "hosts to discover by unicast (overrides dds.peers)")
      ->delimiter(',');
  cmd->add_option("--discovery-server", args->dds.discovery_server,
                  "HOST:PORT of a Fast DDS discovery server (overrides dds.discovery_server)");
  cmd->add_flag("--loopback-only", args->dds.loopback_only,
                "UDP on 127.0.0.1 only: nothing off this machine can reach the node (clrvis run "
                "gives it to the nodes of a run with no peers, discovery server or remote actors)");
  cmd->add_option("--keystore", args->dds.keystore,
                  "DDS Security keystore (clrvis security init; overrides security.keystore): "
                  "the node authenticates as its role, encrypts, and accepts only the run's own");
  cmd->add_option(
      "--identity", args->dds.identity,
      "with a keystore: the identity to authenticate as (e.g. actor-host3, made by "
      "`clrvis security add`; default: the node's role); its certificate names the role");
  cmd->add_option("--permissions", args->dds.permissions,
                  "with a keystore: signed permissions for the run's partition only, instead of "
                  "the identity's standing ones (clrvis run --permissions-ca makes them for its "
                  "nodes; `clrvis security grant` for a node on another host)");
  cmd->add_option("--run-id", args->dds.run_id,
                  "the run's id (clrvis run gives it; an actor joining from another host takes "
                  "it from the run's first line): without a keystore, samples are taken only "
                  "from the run's nodes of the roles that publish them");
  cmd->add_flag("--insecure", args->dds.insecure,
                "with --peers or --discovery-server and no keystore: join a run across hosts "
                "without DDS Security (anyone on the network can join it)");
  cmd->add_option("--status-file", args->status_file,
                  "write the node's last status (role, round, health, counters) here as JSON "
                  "when it stops");
  return cmd;
}

// The partition, run id and run's permissions `clrvis run` gives its nodes by their
// environment (deploy/run/run_folder.h), where --partition, --run-id and --permissions are not
// given.
void TakeRunFromEnvironment(dds::DdsOverrides* dds) {
  const char* permissions = std::getenv(kPermissionsVariable);
  if (dds->permissions.empty() && permissions != nullptr) dds->permissions = permissions;
  const char* partition = std::getenv(kPartitionVariable);
  if (dds->partition.empty() && partition != nullptr) dds->partition = partition;
  const char* run_id = std::getenv(kRunIdVariable);
  if (dds->run_id.empty() && run_id != nullptr) dds->run_id = run_id;
}

// The learner, embedder and labeler draw from the run's seed; an actor draws only from the
// seeds the learner sends it (its slots' streams), so it has no --seed
void AddSeed(CLI::App* cmd, NodeArgs* args) {
  cmd->add_option("--seed", args->seed, "added to the config's seed (env.seed)")
      ->capture_default_str();
}

}  // namespace

void AddNodeCommands(CLI::App* app) {
  auto actor = std::make_shared<NodeArgs>();
  auto* cmd = AddNode(app, "actor",
                      "Run an actor node: PolicyWeights and SampleRequest in, RolloutChunk and "
                      "LabelFrame out",
                      actor);
  cmd->add_option("--id", actor->actor_id,
                  "actor id, unique in the run (what it computes does not depend on it: the "
                  "learner says which rollout and sample slots it takes)")
      ->capture_default_str();
  cmd->add_option("--fault", actor->fault,
                  "tests only (with CLRVIS_TEST_FAULTS=1): never-deliver takes its slots and "
                  "sends nothing of them while its status still comes; die-mid-sample kills "
                  "itself after its first sampling episode");
  cmd->callback([actor] {
    TakeRunFromEnvironment(&actor->dds);
    ExitCode() = RunActor(*actor);
  });

  auto learner = std::make_shared<NodeArgs>();
  cmd = AddNode(app, "learner",
                "Run the learner node (Algorithm 1): rollouts and feedback in, PolicyWeights, "
                "RewardModelWeights and SampleRequest out",
                learner);
  cmd->add_option("--run-dir", learner->run_dir, "where the dataset, checkpoint and logs go")
      ->required();
  cmd->add_flag("--resume", learner->resume, "continue the run in --run-dir from its checkpoint");
  AddSeed(cmd, learner.get());
  cmd->callback([learner] {
    TakeRunFromEnvironment(&learner->dds);
    ExitCode() = RunLearner(*learner);
  });

  auto embedder = std::make_shared<NodeArgs>();
  cmd = AddNode(app, "embedder",
                "Run the embedder node: LabelFrames and RewardModelWeights in, StateMap out",
                embedder);
  cmd->add_option("--map-dir", embedder->map_dir,
                  "also write each round's map (with the oracle rewards) to DIR/round_NNN.csv");
  cmd->add_option("--checkpoint", embedder->checkpoint,
                  "save the encoder and the last map here after every map, and go on from it "
                  "when started again (a resumed run's embedder)");
  AddSeed(cmd, embedder.get());
  cmd->callback([embedder] {
    TakeRunFromEnvironment(&embedder->dds);
    ExitCode() = RunEmbedder(*embedder);
  });

  auto labeler = std::make_shared<NodeArgs>();
  cmd = AddNode(app, "labeler",
                "Run a labeler node (labeler.kind: simulated | drlhp | human): StateMap and "
                "LabelFrames in, ClusterRanking or Comparisons out",
                labeler);
  AddSeed(cmd, labeler.get());
  cmd->callback([labeler] {
    TakeRunFromEnvironment(&labeler->dds);
    ExitCode() = RunLabeler(*labeler);
  });
}

}  // namespace clrvis::cli
