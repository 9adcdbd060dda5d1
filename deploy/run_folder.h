// The folder of a `clrvis run` and the nodes it starts. A new run copies its config into
// RUN/config.yaml and writes RUN/launch.json (actors, domain, env, start time); `--resume RUN`
// reopens them, command-line overrides winning. The node plan: the learner (--run-dir RUN,
// --resume), the embedder (--map-dir RUN/maps), the labeler, actors.count actors
// ("actor-K", --index K), and with --serve-discovery Fast DDS's discovery server first; every
// node with the config, the run's domain and partition, the discovery settings, and its
// status file RUN/logs/NAME.status.json (core/node_report.h). Logs go to RUN/logs/NAME.log.
#pragma once

#include <string>
#include <vector>

#include "core/dds/participant.h"
#include "core/status.h"
#include "deploy/run_config.h"

namespace clrvis::cli {

struct RunRequest {
  std::string config;  // a new run's config; empty with `resume`
  std::string out;     // a new run's folder (default runs/ENV-TIMESTAMP)
  std::string resume;  // the folder of a run to continue
  int actors = -1;     // overrides actors.count (and launch.json's)
  dds::DdsOverrides dds;
  bool serve_discovery = false;
};

struct RunFolder {
  std::string dir;          // absolute
  std::string config_path;  // RUN/config.yaml
  RunConfig config;
  bool resumed = false;
  int actors = 1;
  dds::DdsOverrides dds;  // the run's: domain and partition decided, discovery resolved
};

// Creates the folder of a new run, or reopens one to resume; an error names what is wrong (a
// folder that already holds a run, one that is not a run's, a bad config).
StatusOr<RunFolder> OpenRunFolder(const RunRequest& request);

enum class NodeRole { kLearner, kEmbedder, kLabeler, kActor, kDiscoveryServer };

struct NodeSpec {
  std::string name;  // "learner", "actor-0", ...: its log and status file are named after it
  NodeRole role;
  std::vector<std::string> argv;
};

// The nodes of the run, in the order they start; `clrvis` is this program's path.
StatusOr<std::vector<NodeSpec>> PlanNodes(const RunFolder& run, const std::string& clrvis,
                                          bool serve_discovery);

std::string LogPath(const RunFolder& run, const NodeSpec& node);
std::string StatusPath(const RunFolder& run, const NodeSpec& node);

}  // namespace clrvis::cli
