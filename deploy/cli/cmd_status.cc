// `clrvis status [RUN] [--domain D --partition P ...] [--once] [--json]`: the nodes of a live
// run, from their NodeStatus (deploy/run/node_table.h): role, id, host, health, round, key
// counters and what each says it is doing, with the age of its last status. RUN (a run folder)
// takes the run's domain, partition, run id and keystore from RUN/session.json; without it
// the partition defaults to '*', every run on the domain. Refreshes every --every seconds
// until Ctrl-C (the screen redrawn on a terminal, a JSON line each with --json); --once waits
// --wait seconds, prints once and exits 0, or 1 if it heard no node. Watching a run (RUN, no
// --once), it makes a new participant when the learner, embedder or labeler has not been heard
// for dds.discovery_deadline_s (a DDS Security handshake that stalled would hide it for good).
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <map>
#include <thread>

#include "core/dds/node_status_msg.h"
#include "core/dds/role_endpoints.h"
#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/run/node_table.h"
#include "deploy/run/run_config.h"
#include "deploy/run/run_session.h"

namespace clrvis::cli {
namespace {

std::atomic<bool> stop_status{false};
// the nodes every run has (its actors may all be on other hosts, or none yet)
constexpr const char* kRunRoles[] = {"learner", "embedder", "labeler"};
void OnStatusSignal(int) { stop_status.store(true); }

struct StatusArgs {
  std::string run_dir, config;
  dds::DdsOverrides dds;
  bool once = false, json = false;
  double wait_s = 3, every_s = 1;
};

int ShowStatus(const StatusArgs& args) {
  DdsConfig dds;
  SecurityConfig security;
  dds::DdsOverrides o = args.dds;
  if (!args.config.empty()) {
    auto config = LoadRunConfig(args.config);
    if (!config.ok()) return Fail("status", config.status(), 2);
    dds = config->dds;
    security = config->security;
  }
  if (!args.run_dir.empty()) {  // the run's session; what the command line says wins
    auto session = ReadSession(args.run_dir);
    if (!session.ok()) return Fail("status", session.status(), 2);
    if (o.domain_id < 0) o.domain_id = session->domain_id;
    if (o.partition.empty()) {
      o.partition = session->partition;
      // the launcher's permissions for this run's partition, if the run was given some
      // (`clrvis run --permissions-ca`): with per-run grants only, the one it can join with
      const std::string granted = args.run_dir + "/permissions/launcher.p7s";
      const bool as_launcher = o.identity.empty() || o.identity == "launcher";
      if (o.permissions.empty() && as_launcher && PathExists(granted)) o.permissions = granted;
    }
    if (o.run_id.empty()) o.run_id = session->run_id;
    if (o.keystore.empty()) o.keystore = session->keystore;
    if (o.peers.empty()) o.peers = session->peers;
    if (o.discovery_server.empty()) o.discovery_server = session->discovery_server;
    o.loopback_only = o.loopback_only || session->loopback_only;
    o.insecure = o.insecure || session->insecure;
  }
  if (o.partition.empty()) o.partition = "*";  // every run of the domain
  // it only reads NodeStatus: as the launcher does (its identity under DDS Security)
  const dds::ParticipantOptions options =
      dds::ParticipantOptionsFor(dds, security, o, "status", "launcher");
  if (Status s = dds::CheckSecureAcrossHosts(options, o.insecure); !s.ok()) {
    return Fail("status", s, 2);
  }
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> reader;
  const auto connect = [&]() -> Status {
    reader.reset();  // before its participant
    participant.reset();
    CLRVIS_ASSIGN_OR_RETURN(participant, dds::Participant::Create(options));
    CLRVIS_ASSIGN_OR_RETURN(auto endpoints, dds::RoleEndpoints::Of(participant.get(), "launcher"));
    CLRVIS_ASSIGN_OR_RETURN(reader, endpoints.MakeReader<msg::NodeStatus>());
    CLRVIS_RETURN_IF_ERROR(endpoints.AllMade());
    return Status::Ok();
  };
  if (Status s = connect(); !s.ok()) return Fail("status", s, 2);
  std::signal(SIGINT, OnStatusSignal);
  std::signal(SIGTERM, OnStatusSignal);
  if (!args.json && !args.once) {
    std::printf("status: DDS domain %d, partition '%s'%s (Ctrl-C stops)\n", options.domain_id,
                options.partition.c_str(),
                options.keystore.empty() ? "" : ", DDS Security as 'launcher'");
    std::fflush(stdout);
  }

  NodeTable table;
  // when each of a run's own roles was last heard (or since this participant was made)
  const bool watch_run = !args.run_dir.empty() && !args.once && dds.discovery_deadline_s > 0;
  std::map<std::string, NodeTable::Clock::time_point> heard;
  const auto reset_heard = [&] {
    for (const char* role : kRunRoles) heard[role] = NodeTable::Clock::now();
  };
  reset_heard();
  const auto take = [&] {
    msg::NodeStatus s;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->TakeNext(&s, &info)) {
      const auto writer = participant->WriterOf(info);
      NodeReport r = FromMessage(s);
      if (heard.count(r.role) != 0) heard[r.role] = NodeTable::Clock::now();
      table.Add(writer.key, writer.host, std::move(r), NodeTable::Clock::now(), writer.identity);
    }
  };
  const auto unheard = [&](NodeTable::Clock::time_point now) {
    std::string roles;
    for (const char* role : kRunRoles) {
      if (std::chrono::duration<double>(now - heard[role]).count() > dds.discovery_deadline_s) {
        roles += (roles.empty() ? "" : ", ") + std::string(role);
      }
    }
    return roles;
  };
  const bool terminal = isatty(STDOUT_FILENO) == 1;
  const auto started = NodeTable::Clock::now();
  auto next = started + std::chrono::duration_cast<NodeTable::Clock::duration>(
                            std::chrono::duration<double>(args.once ? args.wait_s : args.every_s));
  while (!stop_status.load()) {
    take();
    const auto now = NodeTable::Clock::now();
    if (now < next) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    table.Forget(now);
    if (const std::string missing = watch_run ? unheard(now) : ""; !missing.empty()) {
      std::fprintf(stderr,
                   "status: no status of the run's %s for %.0f s (dds.discovery_deadline_s): a "
                   "new participant (a DDS Security handshake may have stalled)\n",
                   missing.c_str(), dds.discovery_deadline_s);
      if (Status s = connect(); !s.ok()) return Fail("status", s);
      reset_heard();
    }
    if (args.json) {
      std::printf("%s\n", table.Json(now).c_str());
    } else {
      if (terminal && !args.once) std::printf("\x1b[H\x1b[2J");  // redraw in place
      std::printf("%s", table.Text(now).c_str());
      if (!terminal && !args.once) std::printf("\n");
    }
    std::fflush(stdout);
    if (args.once) return table.size() > 0 ? 0 : 1;
    next = now + std::chrono::duration_cast<NodeTable::Clock::duration>(
                     std::chrono::duration<double>(args.every_s));
  }
  return 0;
}

}  // namespace

void AddStatusCommand(CLI::App* app) {
  auto args = std::make_shared<StatusArgs>();
  auto* cmd = app->add_subcommand(
      "status",
      "Show a live run's nodes: role, host, health, round, counters (Ctrl-C stops); without "
      "RUN or --partition, every run of the domain");
  cmd->add_option("run", args->run_dir,
                  "the run's folder (its session.json says the domain, partition, run id and "
                  "keystore)");
  cmd->add_option("--config", args->config, "take dds and security settings from this config");
  AddReachOptions(cmd, &args->dds, "launcher");
  cmd->add_flag("--once", args->once, "print once (after --wait seconds) and exit");
  cmd->add_flag("--json", args->json, "JSON: one array of nodes per refresh");
  cmd->add_option("--wait", args->wait_s, "with --once: seconds to listen first")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  cmd->add_option("--every", args->every_s, "seconds between refreshes")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  cmd->callback([args] { ExitCode() = ShowStatus(*args); });
}

}  // namespace clrvis::cli
