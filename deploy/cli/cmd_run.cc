// `clrvis run CONFIG` / `clrvis run --resume RUNDIR`: a whole CLRVis run on this machine: the
// run folder and node plan of deploy/run/run_folder.h, supervised by deploy/run/supervisor.h (an
// actor that dies is started again; the run ends when the learner finishes; any other node dying
// stops the run, which `--resume` continues from its last checkpoint with all acknowledged
// feedback), one DDS partition per launch (runs sharing a domain never mix), the learner's
// progress shown from its NodeStatus, and a live dashboard of it
// (deploy/dashboard/dashboard_server.h, on 127.0.0.1 at a free port, its address with its token on
// this terminal; --no-dashboard for none). Ctrl-C stops every node cleanly. At the end the launcher
// writes RUN/logs/launcher.status.json: how the run ended and every node's restarts.
//
// `clrvis run --check-repeat RUN [--out DIR]` runs RUN's config again (all its actors on this
// machine: where they ran does not change the bytes) and reports whether what it computed is
// the same, byte for byte (deploy/run/run_compare.h), or the first file and line that differ.
#include <sys/stat.h>

#include <csignal>
#include <cstdio>
#include <map>
#include <thread>

#include "core/dds/node_status_msg.h"
#include "core/dds/role_endpoints.h"
#include "core/files.h"
#include "core/node_report.h"
#include "deploy/cli/cli.h"
#include "deploy/dashboard/dashboard_server.h"
#include "deploy/run/page_announcer.h"
#include "deploy/run/run_compare.h"
#include "deploy/run/run_record.h"
#include "deploy/run/run_session.h"
#include "deploy/run/supervisor.h"

namespace clrvis::cli {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> interrupted{false};
void OnSignal(int) { interrupted.store(true); }

struct RunArgs {
  RunRequest request;
  double status_every_s = 5;
  std::string check_repeat;  // a run folder to repeat and compare with
  bool dashboard = true;
  DashboardOptions dashboard_options;
  std::string oracle_baseline;  // an oracle PPO run's folder, for the dashboard's curves
};

// What the launcher shows: the learner's NodeStatus.
class Progress {
 public:
  void Update(const NodeReport& s) {
    if (s.role != "learner") return;
    status_ = s;
    have_ = true;
  }
  void Print(double elapsed) {
    if (!have_) {
      std::printf("[%6.0f s] waiting for the learner\n", elapsed);
      std::fflush(stdout);
      return;
    }
    const double steps = static_cast<double>(status_.Counter("env_steps").value_or(0));
    const double rate =
        elapsed > last_elapsed_ ? (steps - last_steps_) / (elapsed - last_elapsed_) : 0.0;
    last_steps_ = steps;
    last_elapsed_ = elapsed;
    std::printf("[%6.0f s] round %u · %.0f/%llu env steps (%.1fk/s) · %s · %llu actor(s)\n",
                elapsed, status_.round, steps,
                static_cast<unsigned long long>(status_.Counter("total_steps").value_or(0)),
                rate / 1000.0, status_.detail.c_str(),
                static_cast<unsigned long long>(status_.Counter("live_actors").value_or(0)));
    std::fflush(stdout);
  }

 private:
  NodeReport status_;
  bool have_ = false;
  double last_steps_ = 0, last_elapsed_ = 0;
};

// The launcher's own view of the run: the nodes' statuses. Over UDP alone with the built-in
// profile: the launcher removes a killed node's shared-memory files (CleanDeadNodesShm), which
// must never race its own participant's use of them.
struct LauncherView {
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> statuses;  // goes first

  ~LauncherView() { Close(); }
  void Close() {
    statuses.reset();
    participant.reset();
  }
};

StatusOr<std::unique_ptr<LauncherView>> OpenLauncherView(const RunFolder& run) {
  dds::ParticipantOptions o =
      dds::ParticipantOptionsFor(run.config.dds, run.config.security, run.dds, "launcher");
  o.permissions = PermissionsOf(run, "launcher");
  if (o.profile_file.empty() && dds::DefaultProfileFile().empty() &&
      o.profile_name == "clrvis_participant") {
    o.profile_name = "clrvis_udp_only";
  }
  auto view = std::make_unique<LauncherView>();
  CLRVIS_ASSIGN_OR_RETURN(view->participant, dds::Participant::Create(o));
  CLRVIS_ASSIGN_OR_RETURN(auto endpoints,
                          dds::RoleEndpoints::Of(view->participant.get(), "launcher"));
  CLRVIS_ASSIGN_OR_RETURN(view->statuses, endpoints.MakeReader<msg::NodeStatus>());
  CLRVIS_RETURN_IF_ERROR(endpoints.AllMade());
  return view;
}

// The run's dashboard (none with --no-dashboard), before any node starts: a port in use stops
// nothing.
StatusOr<std::unique_ptr<DashboardServer>> StartDashboard(const RunArgs& args,
                                                          const RunFolder& run) {
  if (!args.dashboard) return std::unique_ptr<DashboardServer>();
  DashboardSources sources{run.dir, run.config.env.name, LabelerKindName(run.config.labeler.kind),
                           run.config.learner.rounds,
                           args.oracle_baseline.empty() ? "" : Absolute(args.oracle_baseline)};
  return DashboardServer::Start(args.dashboard_options, sources);
}

// What the terminal is told once the nodes are started: where the run is and how other hosts
// join it; the dashboard's address with its token (it goes nowhere else).
void SayStarted(const RunFolder& run, const DashboardServer* dashboard) {
  std::string security;
  if (!run.dds.keystore.empty()) {
    security = ", DDS Security: keystore " + run.dds.keystore +
               (run.permissions_dir.empty() ? "" : ", permissions for this partition only");
  }
  std::printf(
      "run: %s %s: learner, embedder, %s labeler, %d actor(s) on DDS domain %d, "
      "partition %s%s%s\nrun: folder %s (logs in logs/; its nodes: clrvis status %s)\n",
      run.resumed ? "resuming" : "started", run.config.env.name.c_str(),
      LabelerKindName(run.config.labeler.kind), run.actors, run.dds.domain_id,
      run.dds.partition.c_str(), run.dds.loopback_only ? " (this host only: UDP on 127.0.0.1)" : "",
      security.c_str(), run.dir.c_str(), run.dir.c_str());
  if (!run.dds.loopback_only) {
    std::printf("run: nodes on other hosts join with --domain %d --partition %s%s%s\n",
                run.dds.domain_id, run.dds.partition.c_str(),
                run.dds.keystore.empty() ? " --run-id " : " --keystore (an export of) ",
                run.dds.keystore.empty() ? run.dds.run_id.c_str() : run.dds.keystore.c_str());
    if (!run.permissions_dir.empty()) {
      std::printf(
          "run: ... and --permissions FILE of `clrvis security grant KEYSTORE NAME "
          "--partition %s`\n",
          run.dds.partition.c_str());
    }
  }
  if (dashboard != nullptr) std::printf("run: dashboard %s\n", dashboard->Url().c_str());
  std::fflush(stdout);
}

// The launcher's own report: how the run ended and the nodes' restarts.
void WriteLauncherReport(const RunFolder& run, const std::vector<NodeSpec>& nodes,
                         const Supervisor& supervisor, const std::string& ended, bool failed) {
  NodeReport r;
  r.role = "launcher";
  r.node_id = "launcher";
  r.health = failed ? Health::kDegraded : Health::kOk;
  r.detail = ended;
  for (const NodeSpec& n : nodes) r.Add("restarts." + n.name, supervisor.restarts(n.name));
  if (Status s = WriteReport(r, run.dir + "/logs/launcher.status.json"); !s.ok()) {
    std::fprintf(stderr, "run: %s\n", s.ToString().c_str());
  }
}

// How a failed run ended: the node that stopped, how, and why if its last status said.
std::string EndedBy(const Supervisor::Outcome& outcome,
                    const std::map<std::string, NodeReport>& last) {
  const auto said = last.find(outcome.node);
  const std::string why = said != last.end() && said->second.health == Health::kDegraded
                              ? ": " + said->second.detail
                              : "";
  return "the " + outcome.node + " stopped (" + DescribeExit(outcome.exit_status) + ")" + why;
}

int Launch(const RunArgs& args) {
  // what the run and its nodes make is their user's alone: folders 0700, files 0600, Fast DDS's
  // shared-memory segments too
  ::umask(077);
  auto run = OpenRunFolder(args.request);
  if (!run.ok()) return Fail("run", run.status(), 2);
  auto nodes = PlanNodes(*run, SelfExecutable(), args.request.serve_discovery);
  if (!nodes.ok()) return Fail("run", nodes.status(), 2);
  if (run->other_build) {
    std::printf(
        "run: resumed by another binary (%s, commit %s) than the one that started it: "
        "its results may differ from an uninterrupted run's (noted in repeat.json)\n",
        run->other_build->binary.c_str(), run->other_build->commit.c_str());
  }
  auto view = OpenLauncherView(*run);
  if (!view.ok()) return Fail("run", view.status());
  // how `clrvis status RUN` and the dashboard reach this session's nodes
  if (Status s = WriteSession(run->dir, run->dds); !s.ok()) return Fail("run", s);
  auto dashboard = StartDashboard(args, *run);
  if (!dashboard.ok()) return Fail("run", dashboard.status(), 2);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  CleanDeadNodesShm();  // what a killed run (this one, before --resume, or another) left
  Supervisor supervisor(*run, *nodes);
  if (Status s = supervisor.Start(); !s.ok()) return Fail("run", s);
  SayStarted(*run, dashboard->get());

  const std::string& dir = run->dir;
  Progress progress;
  PageAnnouncer page(run->config.labeler.human.host, run->page_token);
  const auto start = Clock::now();
  auto last_print = start;
  Supervisor::Outcome outcome;
  std::map<std::string, NodeReport> last;  // each node's last status, by its id
  const auto take_statuses = [&] {
    msg::NodeStatus s;
    eprosima::fastdds::dds::SampleInfo info;
    while ((*view)->statuses->TakeNext(&s, &info)) {
      NodeReport r = FromMessage(s);
      progress.Update(r);
      if (const auto said = page.Heard(r)) {
        std::printf("run: %s\n", said->c_str());
        std::fflush(stdout);
      }
      if (*dashboard) {
        const auto writer = (*view)->participant->WriterOf(info);
        (*dashboard)->Heard(writer.key, writer.host, r, writer.identity);
      }
      last[r.node_id] = std::move(r);
    }
  };
  // the launcher's own DDS entities go before the shared memory of dead nodes is cleaned (no
  // participant of this process may still use a file the clean-up removes), the dashboard
  // before the participant whose statuses it shows, every step in reverse order of creation
  const auto tear_down = [&] {
    dashboard->reset();
    (*view)->Close();
    CleanDeadNodesShm();
  };
  while (!outcome.over) {
    take_statuses();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (std::chrono::duration<double>(Clock::now() - last_print).count() >= args.status_every_s) {
      progress.Print(elapsed);
      last_print = Clock::now();
    }
    if (interrupted.load()) {
      std::printf("run: interrupted: stopping every node (resume with clrvis run --resume %s)\n",
                  dir.c_str());
      std::fflush(stdout);
      supervisor.StopNodes();
      tear_down();
      WriteLauncherReport(*run, *nodes, supervisor, "interrupted", true);
      return 130;
    }
    outcome = supervisor.Poll();
    if (!outcome.over) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  supervisor.StopNodes();
  take_statuses();  // a node that stopped on an error said why (its log may be on a full disk)
  tear_down();
  if (outcome.failed) {
    const std::string ended = EndedBy(outcome, last);
    std::fprintf(stderr, "run: %s; see %s/logs/%s.log. Continue with: clrvis run --resume %s\n",
                 ended.c_str(), dir.c_str(), outcome.node.c_str(), dir.c_str());
    WriteLauncherReport(*run, *nodes, supervisor, ended, true);
    return 1;
  }
  WriteLauncherReport(*run, *nodes, supervisor, "finished", false);
  std::printf("run: finished in %.0f s: %s/metrics.csv (per round), curve.csv (per update)\n",
              std::chrono::duration<double>(Clock::now() - start).count(), dir.c_str());
  return 0;
}

// Repeats the run in args.check_repeat and compares: 0 the same bytes, 1 a difference (or the
// repeat failed), 2 not a run folder.
int CheckRepeat(const RunArgs& args) {
  std::string dir = args.check_repeat;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  auto record = ReadRunRecord(dir);
  if (!record.ok()) return Fail("run --check-repeat", record.status(), 2);
  auto config = LoadRunConfig(dir + "/" + record->config);
  if (!config.ok()) return Fail("run --check-repeat", config.status(), 2);
  if (config->labeler.kind == LabelerKind::kHuman) {
    return Fail("run --check-repeat",
                InvalidArgument(dir + " was labelled by a person (labeler.kind: human): a "
                                      "person's rankings cannot be repeated"),
                2);
  }
  const BuildInfo build = ThisBuild();
  std::printf("check-repeat: %s was run by clrvis %s (binary %s): %s\n", dir.c_str(),
              record->build.commit.c_str(), record->build.binary.c_str(),
              record->build.Flavour().c_str());
  if (build.Flavour() != record->build.Flavour()) {
    std::printf(
        "check-repeat: this build is another flavour (%s): its bytes can differ for "
        "that reason alone (docs/repeatability.md)\n",
        build.Flavour().c_str());
  } else if (build.binary != record->build.binary) {
    std::printf(
        "check-repeat: this is another binary (%s, commit %s) of the same flavour: the "
        "bytes differ only where the code computes differently\n",
        build.binary.c_str(), build.commit.c_str());
  }
  if (!record->resumed_with.empty()) {
    std::printf("check-repeat: the run was resumed by %zu other binary(ies)\n",
                record->resumed_with.size());
  }
  RunArgs repeat;
  repeat.status_every_s = args.status_every_s;
  repeat.request = args.request;
  repeat.request.config = dir + "/" + record->config;
  repeat.request.resume.clear();
  if (repeat.request.out.empty()) repeat.request.out = dir + "-repeat";
  repeat.request.actors = record->actors;  // all of them here
  repeat.dashboard = args.dashboard;
  std::fflush(stdout);
  if (const int rc = Launch(repeat); rc != 0) {
    std::fprintf(stderr, "check-repeat: the repeated run did not finish (exit %d)\n", rc);
    return 1;
  }
  const std::string out = repeat.request.out;
  std::vector<std::string> compared;
  if (auto d = FirstDifference(dir, out, &compared)) {
    std::printf("check-repeat: DIFFERENT: A = %s, B = %s\n%s\n", dir.c_str(), out.c_str(),
                d->Describe().c_str());
    return 1;
  }
  std::printf(
      "check-repeat: the same bytes in all %zu files that hold what the run computed "
      "(%s and %s)\n",
      compared.size(), dir.c_str(), out.c_str());
  return 0;
}

}  // namespace

void AddRunCommand(CLI::App* app) {
  auto args = std::make_shared<RunArgs>();
  RunRequest& r = args->request;
  auto* cmd = app->add_subcommand(
      "run",
      "A whole run on this machine: learner, embedder, labeler and actors as separate "
      "processes over DDS, supervised, with progress; Ctrl-C stops it, --resume continues");
  cmd->add_option("config", r.config, "run config (deploy/configs/ENV.yaml)");
  cmd->add_option("--check-repeat", args->check_repeat,
                  "run the config of this run folder again (into --out, default RUN-repeat) "
                  "and report whether it computed the same bytes, or where it first differs");
  cmd->add_option("--out", r.out, "run folder (default runs/ENV-TIMESTAMP)");
  cmd->add_option("--resume", r.resume, "continue the run in this folder");
  cmd->add_option("--actors", r.actors,
                  "actor processes to start on this machine (default actors.count: the run "
                  "has actors.count actors in all, the others join from other hosts)");
  cmd->add_option("--domain", r.dds.domain_id, "DDS domain (overrides dds.domain_id)");
  cmd->add_option("--partition", r.dds.partition,
                  "DDS partition of the run (default: a random one, so runs never mix); tools "
                  "that join the run use it");
  cmd->add_option("--peers", r.dds.peers, "hosts to discover by unicast (overrides dds.peers)")
      ->delimiter(',');
  cmd->add_option("--discovery-server", r.dds.discovery_server,
                  "HOST:PORT of a Fast DDS discovery server every node uses");
  cmd->add_flag("--serve-discovery", r.serve_discovery,
                "also start that discovery server (fast-discovery-server) as part of the run");
  cmd->add_option("--keystore", r.dds.keystore,
                  "DDS Security keystore of every node (clrvis security init; overrides "
                  "security.keystore)");
  cmd->add_option("--permissions-ca", r.permissions_ca,
                  "with a keystore: the CA folder (security init's DIR.ca, or a copy of its "
                  "permissions CA) that signs, at each launch, every node's and the launcher's "
                  "permissions for this launch's partition only (RUN/permissions/); nodes on "
                  "other hosts then need theirs from `clrvis security grant`");
  cmd->add_flag("--insecure", r.dds.insecure,
                "run across hosts without DDS Security (refused otherwise): anyone on the "
                "network can join the run");
  cmd->add_option("--status-every", args->status_every_s, "seconds between progress lines")
      ->capture_default_str();
  cmd->add_flag("!--no-dashboard", args->dashboard, "serve no dashboard");
  cmd->add_option("--dashboard-port", args->dashboard_options.port,
                  "the dashboard's port (default: a free one)");
  cmd->add_option("--dashboard-host", args->dashboard_options.host,
                  "the address the dashboard listens on")
      ->capture_default_str();
  cmd->add_flag("--dashboard-allow-remote", args->dashboard_options.allow_remote,
                "let the dashboard listen on an address other machines reach (plaintext HTTP)");
  cmd->add_option("--oracle-baseline", args->oracle_baseline,
                  "an oracle PPO run's folder (clrvis oracle --out) to draw beside the run");
  cmd->callback(
      [args] { ExitCode() = args->check_repeat.empty() ? Launch(*args) : CheckRepeat(*args); });
}

}  // namespace clrvis::cli
