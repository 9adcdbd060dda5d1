// `clrvis status [RUN] [--domain D --partition P ...] [--once] [--json]`: the nodes of a live
// run, from their NodeStatus (deploy/node_table.h): role, id, host, health, round, key
// counters and what each says it is doing, with the age of its last status. RUN (a run folder)
// takes the run's domain, partition, run id and keystore from RUN/session.json; without it
// the partition defaults to '*', every run on the domain. Refreshes every --every seconds
// until Ctrl-C (the screen redrawn on a terminal, a JSON line each with --json); --once waits
// --wait seconds, prints once and exits 0, or 1 if it heard no node.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <thread>

#include "core/dds/endpoint.h"
#include "core/dds/node_status_msg.h"
#include "deploy/cli.h"
#include "deploy/node_table.h"
#include "deploy/run_config.h"
#include "deploy/run_session.h"

namespace clrvis::cli {
namespace {

std::atomic<bool> stop_status{false};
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
    if (o.partition.empty()) o.partition = session->partition;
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
  auto participant = dds::Participant::Create(options);
  if (!participant.ok()) return Fail("status", participant.status(), 2);
  auto reader = dds::Reader<msg::NodeStatus>::Create(participant->get());
  if (!reader.ok()) return Fail("status", reader.status());
  std::signal(SIGINT, OnStatusSignal);
  std::signal(SIGTERM, OnStatusSignal);
  if (!args.json && !args.once) {
    std::printf("status: DDS domain %d, partition '%s'%s (Ctrl-C stops)\n", options.domain_id,
                options.partition.c_str(),
                options.keystore.empty() ? "" : ", DDS Security as 'launcher'");
    std::fflush(stdout);
  }

  NodeTable table;
  const auto take = [&] {
    msg::NodeStatus s;
    eprosima::fastdds::dds::SampleInfo info;
    while ((*reader)->TakeNext(&s, &info)) {
      const auto writer = (*participant)->WriterOf(info);
      table.Add(writer.key, writer.host, FromMessage(s), NodeTable::Clock::now());
    }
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
