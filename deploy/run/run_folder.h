// The folder of a `clrvis run` and the nodes it starts. A new run copies its config into
// RUN/config.yaml and writes RUN/launch.json (actors, domain, env, start time) and
// RUN/repeat.json (deploy/run/run_record.h); `--resume RUN` reopens them, command-line overrides
// winning, and notes in repeat.json a binary other than the one that started the run. The node
// plan: the learner (--run-dir RUN,
// --resume), the embedder (--map-dir RUN/maps,
// --checkpoint RUN/embedder.ckpt), the labeler, actors.count actors
// ("actor-K"; --actors N starts N here instead, the rest of the run's joining from other
// hosts), and with --serve-discovery Fast DDS's discovery server first; every
// node with the config, the run's domain and partition, the discovery settings, and its
// status file RUN/logs/NAME.status.json (core/node_report.h), the run's keystore or else its
// run id (core/dds/run_identity.h, drawn once, in launch.json), and --loopback-only when the
// run is all on this host (no peers, no discovery server, every actor local); the human
// labeler also with
// its page's token in its environment. Logs go to RUN/logs/NAME.log. A run's partition is never
// a capture partition (core/dds/roles.h). With --permissions-ca every node and the launcher get
// permissions for this launch's partition only (RUN/permissions/, 0700).
// The folder is locked (RUN/.lock, core/folder_lock.h) from before anything is written in it
// until the RunFolder is gone; config.yaml and launch.json are written atomically.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/build_info.h"
#include "core/dds/participant.h"
#include "core/folder_lock.h"
#include "core/status.h"
#include "deploy/run/run_config.h"

namespace clrvis::cli {

struct RunRequest {
  std::string config;  // a new run's config; empty with `resume`
  std::string out;     // a new run's folder (default runs/ENV-TIMESTAMP)
  std::string resume;  // the folder of a run to continue
  int actors = -1;     // actor processes to start here (default actors.count; launch.json's)
  dds::DdsOverrides dds;
  bool serve_discovery = false;
  // with a keystore: the offline CA folder whose permissions CA signs, at each launch, every
  // local node's and the launcher's permissions for this launch's partition only
  // (RUN/permissions/IDENTITY.p7s, deploy/security/keystore.h GrantPartition). Empty: the
  // identities' standing permissions (every partition).
  std::string permissions_ca;
};

// The environment variable through which the launcher gives the human labeler its page's
// token (never argv, a log or a file of the run).
inline constexpr char kLabelerTokenVariable[] = "CLRVIS_LABELER_TOKEN";
// The variables through which it gives every node the run's partition and id: not argv, which
// every local user can read (/proc/PID/cmdline); a node's --partition and --run-id win.
inline constexpr char kPartitionVariable[] = "CLRVIS_PARTITION";
inline constexpr char kRunIdVariable[] = "CLRVIS_RUN_ID";
// ... and, with --permissions-ca, its permissions for the run's partition (a file's path)
inline constexpr char kPermissionsVariable[] = "CLRVIS_PERMISSIONS";

struct RunFolder {
  std::string dir;          // absolute
  std::string config_path;  // RUN/config.yaml
  RunConfig config;
  bool resumed = false;
  int actors = 1;
  dds::DdsOverrides dds;  // the run's: domain and partition decided, discovery resolved
  // resumed by a binary other than the one that started it (its bytes may differ from an
  // uninterrupted run's): that binary's build
  std::optional<BuildInfo> other_build;
  // held while the run runs: a second `clrvis run --resume` of the folder is refused
  std::shared_ptr<FolderLock> lock;
  // the labeling page's token this session (human labeler): the config's, else a new one; the
  // copied config.yaml never holds it
  std::string page_token;
  // the identities the run's local participants use (under a keystore), and where their
  // permissions for this launch's partition are (RunRequest::permissions_ca; empty: none)
  std::vector<std::string> identities;
  std::string permissions_dir;
};

// RUN/permissions/IDENTITY.p7s of a run with --permissions-ca ("" without).
std::string PermissionsOf(const RunFolder& run, const std::string& identity);

// Creates the folder of a new run, or reopens one to resume; an error names what is wrong (a
// folder that already holds a run, one that is not a run's, a bad config).
StatusOr<RunFolder> OpenRunFolder(const RunRequest& request);

enum class NodeRole { kLearner, kEmbedder, kLabeler, kActor, kDiscoveryServer };

struct NodeSpec {
  std::string name;  // "learner", "actor-0", ...: its log and status file are named after it
  NodeRole role;
  std::vector<std::string> argv;
  std::vector<std::string> env = {};  // "NAME=VALUE" entries for it alone
};

// The nodes of the run, in the order they start; `clrvis` is this program's path.
StatusOr<std::vector<NodeSpec>> PlanNodes(const RunFolder& run, const std::string& clrvis,
                                          bool serve_discovery);

std::string LogPath(const RunFolder& run, const NodeSpec& node);
std::string StatusPath(const RunFolder& run, const NodeSpec& node);

}  // namespace clrvis::cli
