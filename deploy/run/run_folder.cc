#include "deploy/run/run_folder.h"

#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/dds/roles.h"
#include "core/dds/run_identity.h"
#include "core/dds/security.h"
#include "core/files.h"
#include "core/http/page_guard.h"
#include "deploy/run/run_record.h"
#include "deploy/security/keystore.h"

namespace clrvis::cli {
namespace {

std::string Timestamp() {
  const std::time_t t = std::time(nullptr);
  char s[32];
  std::strftime(s, sizeof(s), "%Y%m%d-%H%M%S", std::localtime(&t));
  return s;
}

// A partition no other run picks: runs sharing a domain never mix.
std::string RandomPartition() {
  std::random_device device;
  char name[32];
  std::snprintf(name, sizeof(name), "clrvis-%08x", device());
  return name;
}

// A new run's repeat.json; a resumed one's notes a binary other than those before.
Status RecordBuild(RunFolder* run) {
  const BuildInfo build = ThisBuild();
  auto record = ReadRunRecord(run->dir);
  if (!run->resumed || record.status().code() == StatusCode::kNotFound) {
    RunRecord r;
    r.build = build;
    r.seed = run->config.env.seed;
    r.actors = run->config.actors.count;
    r.envs = run->config.actors.envs;
    r.local_actors = run->actors;
    return WriteRunRecord(run->dir, r);
  }
  if (!record.ok()) return record.status();
  bool known = record->build.binary == build.binary;
  for (const BuildInfo& b : record->resumed_with) known = known || b.binary == build.binary;
  if (!known) {
    record->resumed_with.push_back(build);
    run->other_build = build;
    return WriteRunRecord(run->dir, *record);
  }
  return Status::Ok();
}

// The config's text for RUN/config.yaml: as it is, unless it sets the labeling page's token,
// which is taken out (the file is then written again by yaml-cpp, without its comments).
std::string WithoutPageToken(const std::string& text) {
  YAML::Node root = YAML::Load(text);  // already loaded once: it parses
  YAML::Node human = root["labeler"]["human"];
  if (!human.IsMap() || !human["token"]) return text;
  human.remove("token");
  YAML::Emitter out;
  out << root;
  std::printf("run: labeler.human.token is not copied into the run folder's config.yaml\n");
  return std::string("# copied by clrvis run, without labeler.human.token\n") + out.c_str() + "\n";
}

// The run's keystore: --keystore, else the one in launch.json (the run's start resolved a
// relative security.keystore against its config's folder); every identity the run's nodes use
// checked. A run across hosts needs one, or --insecure (when it started or now).
Status ResolveSecurity(const nlohmann::json& launch, RunFolder* run) {
  std::string& keystore = run->dds.keystore;
  if (!keystore.empty()) {
    keystore = Absolute(keystore);
  } else if (launch.contains("keystore") && launch["keystore"].is_string()) {
    keystore = launch["keystore"].get<std::string>();
  }
  run->dds.insecure =
      run->dds.insecure || (launch.contains("insecure") && launch["insecure"].is_boolean() &&
                            launch["insecure"].get<bool>());
  if (keystore.empty()) {
    if (!run->dds.loopback_only && !run->dds.insecure) return dds::AcrossHostsWithoutSecurity();
    return Status::Ok();
  }
  if (!run->dds.discovery_server.empty()) {
    return InvalidArgument(
        "a discovery server is not used with DDS Security here: give the hosts as --peers");
  }
  run->identities = {"launcher", "learner", "embedder", "labeler"};
  if (run->actors > 0) run->identities.push_back("actor");
  for (const std::string& identity : run->identities) {
    CLRVIS_RETURN_IF_ERROR(dds::CheckKeystore(keystore, identity));
  }
  return Status::Ok();
}

// A run folder this user may use: if it exists, a folder (not a symbolic link) of this user's;
// it is made readable by its owner only
Status CheckOwnFolder(const std::string& dir) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) return Status::Ok();  // made here
  if (S_ISLNK(st.st_mode)) {
    return FailedPrecondition("the run folder '" + dir +
                              "' is a symbolic link: give the folder it points to");
  }
  if (!S_ISDIR(st.st_mode)) return FailedPrecondition("'" + dir + "' is not a folder");
  if (st.st_uid != ::geteuid()) {
    return FailedPrecondition("the run folder '" + dir + "' belongs to user " +
                              std::to_string(st.st_uid) +
                              ", not to this one: a run writes only into its own folders");
  }
  return Status::Ok();
}

Status MakePrivate(const std::string& dir) {
  if (::chmod(dir.c_str(), 0700) != 0) {
    return IoError("cannot chmod 700 '" + dir + "': " + std::strerror(errno));
  }
  return Status::Ok();
}

// Every local identity's permissions for this launch's partition, signed with the permissions
// CA of `ca_dir` (before anything is written: a refusal changes nothing)
using SignedPermissions = std::vector<std::pair<std::string, std::string>>;  // identity, text
StatusOr<SignedPermissions> SignRunPermissions(const std::string& ca_dir, const RunFolder& run) {
  if (run.dds.keystore.empty()) {
    return InvalidArgument(
        "--permissions-ca is for a run with a keystore (security.keystore or --keystore)");
  }
  SignedPermissions signed_permissions;
  for (const std::string& identity : run.identities) {
    CLRVIS_ASSIGN_OR_RETURN(
        std::string text, GrantPartition({run.dds.keystore, ca_dir, identity, run.dds.partition}));
    signed_permissions.emplace_back(identity, std::move(text));
  }
  return signed_permissions;
}

// ... into RUN/permissions/ (replaced at each launch: a launch has a partition of its own)
Status WriteRunPermissions(const SignedPermissions& signed_permissions, RunFolder* run) {
  const std::string dir = run->dir + "/permissions";
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(dir));
  CLRVIS_RETURN_IF_ERROR(MakePrivate(dir));
  for (const auto& [identity, text] : signed_permissions) {
    CLRVIS_RETURN_IF_ERROR(ReplaceFile(dir + "/" + identity + ".p7s", text, 0600));
  }
  run->permissions_dir = dir;
  return Status::Ok();
}

}  // namespace

StatusOr<RunFolder> OpenRunFolder(const RunRequest& request) {
  if (request.config.empty() == request.resume.empty()) {
    return InvalidArgument("give a CONFIG or --resume RUNDIR (not both)");
  }
  RunFolder run;
  nlohmann::json launch;
  run.resumed = !request.resume.empty();
  if (run.resumed) {
    run.dir = Absolute(request.resume);
    CLRVIS_RETURN_IF_ERROR(CheckOwnFolder(run.dir));
    run.config_path = run.dir + "/config.yaml";
    std::ifstream in(run.dir + "/launch.json");
    launch = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (launch.is_discarded() || !launch.is_object()) {
      return NotFound("'" + run.dir +
                      "/launch.json' is missing or not JSON: not a run folder of "
                      "clrvis run");
    }
    CLRVIS_ASSIGN_OR_RETURN(run.lock, FolderLock::Acquire(run.dir));
  }
  CLRVIS_ASSIGN_OR_RETURN(run.config,
                          LoadRunConfig(run.resumed ? run.config_path : request.config));
  if (!run.resumed) {  // what launch.json will say
    CLRVIS_ASSIGN_OR_RETURN(const std::string run_id, dds::NewRunId());
    launch = {
        {"run_id", run_id},
        {"actors", request.actors >= 0 ? request.actors : run.config.actors.count},
        {"domain", request.dds.domain_id >= 0 ? request.dds.domain_id : run.config.dds.domain_id},
        {"env", run.config.env.name},
        {"keystore", request.dds.keystore.empty() ? run.config.security.keystore
                                                  : Absolute(request.dds.keystore)},
        {"insecure", request.dds.insecure},
        {"started", Timestamp()}};
  }
  run.actors = request.actors >= 0 ? request.actors : launch.value("actors", 1);
  run.dds = request.dds;
  run.dds.domain_id =
      request.dds.domain_id >= 0 ? request.dds.domain_id : launch.value("domain", 0);
  if (run.dds.partition.empty()) run.dds.partition = RandomPartition();
  if (run.dds.partition == dds::kNoRunPartition) {
    return InvalidArgument(std::string("--partition '") + dds::kNoRunPartition +
                           "' is the one of no run (identities with per-run grants only name it)");
  }
  if (dds::IsCapturePartition(run.dds.partition)) {
    return InvalidArgument("--partition '" + run.dds.partition + "' is a capture partition (" +
                           dds::kCapturePartitionPrefix +
                           "*, where captures are replayed): a run's is never one");
  }
  if (run.dds.peers.empty()) run.dds.peers = run.config.dds.peers;
  if (run.dds.discovery_server.empty()) run.dds.discovery_server = run.config.dds.discovery_server;
  if (request.serve_discovery && run.dds.discovery_server.empty()) {
    return InvalidArgument("--serve-discovery needs --discovery-server HOST:PORT");
  }
  // one host: UDP on loopback only, so nothing off the machine can join or read
  run.dds.loopback_only = run.dds.peers.empty() && run.dds.discovery_server.empty() &&
                          run.actors >= run.config.actors.count;
  CLRVIS_RETURN_IF_ERROR(ResolveSecurity(launch, &run));  // before anything is written
  SignedPermissions permissions;
  if (!request.permissions_ca.empty()) {
    CLRVIS_ASSIGN_OR_RETURN(permissions, SignRunPermissions(request.permissions_ca, run));
  } else if (!run.dds.keystore.empty()) {
    for (const std::string& identity : run.identities) {
      CLRVIS_ASSIGN_OR_RETURN(
          const bool per_run_only,
          dds::GrantsPerRunOnly(dds::KeystoreFilesOf(run.dds.keystore, identity).permissions));
      if (per_run_only) {
        return FailedPrecondition("identity '" + identity + "' of keystore '" + run.dds.keystore +
                                  "' has per-run grants only (its standing permissions join no "
                                  "run): start the run with --permissions-ca CADIR");
      }
    }
  }
  if (run.dds.keystore.empty() && run.dds.run_id.empty()) {
    if (launch.contains("run_id") && launch["run_id"].is_string()) {
      run.dds.run_id = launch["run_id"].get<std::string>();
    } else {  // a run started before runs had ids
      CLRVIS_ASSIGN_OR_RETURN(run.dds.run_id, dds::NewRunId());
    }
  }
  if (!run.dds.run_id.empty()) CLRVIS_RETURN_IF_ERROR(dds::ParseRunId(run.dds.run_id).status());

  if (!run.resumed) {
    run.dir = Absolute(request.out.empty() ? "runs/" + run.config.env.name + "-" + Timestamp()
                                           : request.out);
    if (PathExists(run.dir + "/launch.json")) {
      return AlreadyExists("'" + run.dir + "' already holds a run: --resume it");
    }
    CLRVIS_RETURN_IF_ERROR(CheckOwnFolder(run.dir));
    CLRVIS_RETURN_IF_ERROR(MakeDirectories(run.dir + "/logs"));
    CLRVIS_RETURN_IF_ERROR(MakePrivate(run.dir));
    CLRVIS_ASSIGN_OR_RETURN(run.lock, FolderLock::Acquire(run.dir));
    if (PathExists(run.dir + "/launch.json")) {  // another process's run, started meanwhile
      return AlreadyExists("'" + run.dir + "' already holds a run: --resume it");
    }
    CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(request.config, 1 << 20));
    run.config_path = run.dir + "/config.yaml";
    CLRVIS_RETURN_IF_ERROR(ReplaceFile(run.config_path, WithoutPageToken(text), 0600));
    CLRVIS_RETURN_IF_ERROR(ReplaceFile(run.dir + "/launch.json", launch.dump(1) + "\n", 0600));
  }
  if (!permissions.empty()) CLRVIS_RETURN_IF_ERROR(WriteRunPermissions(permissions, &run));
  CLRVIS_RETURN_IF_ERROR(RecordBuild(&run));
  if (run.config.labeler.kind == LabelerKind::kHuman) {
    run.page_token = run.config.labeler.human.token;
    if (run.page_token.empty()) {
      CLRVIS_ASSIGN_OR_RETURN(run.page_token, PageGuard::NewToken());
    }
  }
  return run;
}

std::string PermissionsOf(const RunFolder& run, const std::string& identity) {
  return run.permissions_dir.empty() ? "" : run.permissions_dir + "/" + identity + ".p7s";
}

std::string LogPath(const RunFolder& run, const NodeSpec& node) {
  return run.dir + "/logs/" + node.name + ".log";
}

std::string StatusPath(const RunFolder& run, const NodeSpec& node) {
  return run.dir + "/logs/" + node.name + ".status.json";
}

StatusOr<std::vector<NodeSpec>> PlanNodes(const RunFolder& run, const std::string& clrvis,
                                          bool serve_discovery) {
  std::vector<NodeSpec> nodes;
  auto add = [&](const std::string& name, NodeRole role, std::vector<std::string> extra) {
    NodeSpec n{name, role, {}};
    if (role == NodeRole::kDiscoveryServer) {
      n.argv = std::move(extra);
    } else {
      const char* command = role == NodeRole::kLearner    ? "learner"
                            : role == NodeRole::kEmbedder ? "embedder"
                            : role == NodeRole::kLabeler  ? "labeler"
                                                          : "actor";
      n.argv = {clrvis,          command,           "--config",
                run.config_path, "--domain",        std::to_string(run.dds.domain_id),
                "--status-file", StatusPath(run, n)};
      n.env.push_back(std::string(kPartitionVariable) + "=" + run.dds.partition);
      if (!run.dds.run_id.empty()) {
        n.env.push_back(std::string(kRunIdVariable) + "=" + run.dds.run_id);
      }
      if (!run.permissions_dir.empty()) {  // a node's identity is its role's
        n.env.push_back(std::string(kPermissionsVariable) + "=" + PermissionsOf(run, command));
      }
      if (!run.dds.discovery_server.empty()) {
        n.argv.insert(n.argv.end(), {"--discovery-server", run.dds.discovery_server});
      }
      for (const std::string& p : run.dds.peers) n.argv.insert(n.argv.end(), {"--peers", p});
      if (run.dds.loopback_only) n.argv.push_back("--loopback-only");
      if (!run.dds.keystore.empty()) n.argv.insert(n.argv.end(), {"--keystore", run.dds.keystore});
      if (run.dds.insecure) n.argv.push_back("--insecure");
      n.argv.insert(n.argv.end(), extra.begin(), extra.end());
    }
    nodes.push_back(std::move(n));
  };
  if (serve_discovery) {
    // Fast DDS's own discovery server (Debian fastdds-tools), as server 0 on HOST:PORT
    std::string address;
    int port = 0;
    CLRVIS_RETURN_IF_ERROR(ParseHostPort(run.dds.discovery_server, &address, &port));
    add("discovery-server", NodeRole::kDiscoveryServer,
        {"/usr/bin/fast-discovery-server", "-i", "0", "-l", address, "-p",
         std::to_string(port == 0 ? 11811 : port)});
  }
  std::vector<std::string> learner = {"--run-dir", run.dir};
  if (run.resumed) learner.push_back("--resume");
  add("learner", NodeRole::kLearner, learner);
  add("embedder", NodeRole::kEmbedder,
      {"--map-dir", run.dir + "/maps", "--checkpoint", run.dir + "/embedder.ckpt"});
  add("labeler", NodeRole::kLabeler, {});
  if (!run.page_token.empty()) {
    nodes.back().env.push_back(std::string(kLabelerTokenVariable) + "=" + run.page_token);
  }
  for (int k = 0; k < run.actors; ++k) {
    const std::string id = "actor-" + std::to_string(k);
    add(id, NodeRole::kActor, {"--id", id});
  }
  return nodes;
}

}  // namespace clrvis::cli
