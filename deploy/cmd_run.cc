// `clrvis run CONFIG` / `clrvis run --resume RUNDIR`: a whole CLRVis run on this machine. Starts
// the learner, embedder, labeler and actors.count actors as separate processes that talk only
// over DDS (one partition per launch, so runs sharing a domain never mix), supervises them, and
// shows the learner's progress. An actor that dies is restarted (it picks up the newest weights,
// which are transient-local); the run ends when the learner finishes; any other node dying
// stops the run, which `--resume` continues from its last checkpoint with all acknowledged
// feedback. Ctrl-C stops every node cleanly. The run folder holds config.yaml, launch.json,
// logs/NODE.log, metrics.csv (per round), curve.csv (per PPO update), comparisons.log (every
// state and ranking), learner.ckpt, maps/round_NNN.csv (each round's map with the states'
// oracle rewards, for figures) and the human labeler's log.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "core/dds/endpoint.h"
#include "core/files.h"
#include "deploy/cli.h"
#include "deploy/run_config.h"
#include "deploy/supervisor.h"

namespace clrvis::cli {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> interrupted{false};
void OnSignal(int) { interrupted.store(true); }

struct RunArgs {
  std::string config;
  std::string out;
  std::string resume;
  int actors = -1;
  int domain = -1;
  std::string partition;
  std::vector<std::string> peers;
  std::string discovery_server;
  bool serve_discovery = false;
  double status_every_s = 5;
};

std::string Absolute(const std::string& path) {
  if (!path.empty() && path[0] == '/') return path;
  char cwd[4096];
  return std::string(::getcwd(cwd, sizeof(cwd)) ? cwd : ".") + "/" + path;
}

std::string Timestamp() {
  const std::time_t t = std::time(nullptr);
  char s[32];
  std::strftime(s, sizeof(s), "%Y%m%d-%H%M%S", std::localtime(&t));
  return s;
}

struct Node {
  std::string name;
  std::vector<std::string> argv;
  ChildProcess process;
  int restarts = 0;
  Clock::time_point started;
};

// What the launcher shows: the learner's NodeStatus.
class Progress {
 public:
  void Update(const msg::NodeStatus& s) {
    if (s.role() != "learner") return;
    status_ = s;
    have_ = true;
  }
  void Print(double elapsed) {
    if (!have_) {
      std::printf("[%6.0f s] waiting for the learner\n", elapsed);
      std::fflush(stdout);
      return;
    }
    std::map<std::string, uint64_t> c;
    for (const auto& counter : status_.counters()) c[counter.name()] = counter.value();
    const double steps = static_cast<double>(c["env_steps"]);
    const double rate = elapsed > last_elapsed_ ? (steps - last_steps_) / (elapsed - last_elapsed_)
                                                : 0.0;
    last_steps_ = steps;
    last_elapsed_ = elapsed;
    std::printf("[%6.0f s] round %u · %.0f/%llu env steps (%.1fk/s) · %s · %llu actor(s)\n",
                elapsed, status_.iteration(), steps,
                static_cast<unsigned long long>(c["total_steps"]), rate / 1000.0,
                status_.detail().c_str(), static_cast<unsigned long long>(c["live_actors"]));
    std::fflush(stdout);
  }

 private:
  msg::NodeStatus status_;
  bool have_ = false;
  double last_steps_ = 0, last_elapsed_ = 0;
};

// Echoes the labeling page's address from the human labeler's log as it appears there: the
// person at this terminal needs it.
class PageAddress {
 public:
  explicit PageAddress(std::string log) : log_(std::move(log)) {}
  void Poll() {
    std::ifstream in(log_);
    in.seekg(static_cast<std::streamoff>(offset_));
    std::string line;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // a line still being written: read it whole next time
      offset_ += line.size() + 1;
      if (line.find("http://") != std::string::npos) {
        std::printf("run: %s\n", line.c_str());
        std::fflush(stdout);
      }
    }
  }

 private:
  std::string log_;
  size_t offset_ = 0;
};

void StopAll(std::vector<Node>* nodes) {
  for (Node& n : *nodes) n.process.Signal(SIGINT);
  for (Node& n : *nodes) {
    if (!n.process.Wait(std::chrono::seconds(20))) {
      std::fprintf(stderr, "run: %s did not stop in 20 s: killed\n", n.name.c_str());
      n.process.Signal(SIGKILL);
      n.process.Wait(std::chrono::seconds(5));
    }
  }
}

int Launch(const RunArgs& args) {
  // the run folder and its config
  std::string dir, config_path;
  nlohmann::json launch;
  const bool resume = !args.resume.empty();
  if (resume) {
    dir = Absolute(args.resume);
    config_path = dir + "/config.yaml";
    std::ifstream in(dir + "/launch.json");
    launch = nlohmann::json::parse(in, nullptr, false);
    if (launch.is_discarded() || !launch.is_object()) {
      return Fail("run", NotFound("'" + dir + "/launch.json' is missing or not JSON: not a run "
                                  "folder of clrvis run"), 2);
    }
  } else {
    config_path = args.config;
  }
  auto config = LoadRunConfig(config_path);
  if (!config.ok()) return Fail("run", config.status(), 2);
  if (!resume) {
    dir = Absolute(args.out.empty() ? "runs/" + config->env.name + "-" + Timestamp() : args.out);
    if (::access((dir + "/launch.json").c_str(), F_OK) == 0) {
      return Fail("run", AlreadyExists("'" + dir + "' already holds a run: --resume it"), 2);
    }
    if (Status s = MakeDirectories(dir + "/logs"); !s.ok()) return Fail("run", s);
    std::ifstream src(config_path, std::ios::binary);
    std::ofstream(dir + "/config.yaml", std::ios::binary) << src.rdbuf();
    config_path = dir + "/config.yaml";
    launch = {{"actors", args.actors >= 0 ? args.actors : config->actors.count},
              {"domain", args.domain >= 0 ? args.domain : config->dds.domain_id},
              {"env", config->env.name},
              {"started", Timestamp()}};
    std::ofstream(dir + "/launch.json") << launch.dump(1) << "\n";
  }
  const int actors = args.actors >= 0 ? args.actors : launch.value("actors", 1);
  const int domain = args.domain >= 0 ? args.domain : launch.value("domain", 0);
  std::string partition = args.partition;
  if (partition.empty()) {
    std::random_device device;
    char name[32];
    std::snprintf(name, sizeof(name), "clrvis-%08x", device());
    partition = name;
  }

  const std::string self = SelfExecutable();
  const std::vector<std::string> peers = args.peers.empty() ? config->dds.peers : args.peers;
  const std::string discovery_server =
      args.discovery_server.empty() ? config->dds.discovery_server : args.discovery_server;
  if (args.serve_discovery && discovery_server.empty()) {
    return Fail("run", InvalidArgument("--serve-discovery needs --discovery-server HOST:PORT"), 2);
  }
  auto node_argv = [&](const std::string& role) {
    std::vector<std::string> argv{self,     role,         "--config",   config_path,
                                  "--domain", std::to_string(domain), "--partition", partition};
    if (!discovery_server.empty()) argv.insert(argv.end(), {"--discovery-server", discovery_server});
    for (const std::string& p : peers) argv.insert(argv.end(), {"--peers", p});
    return argv;
  };
  std::vector<Node> nodes;
  auto add = [&](const std::string& name, std::vector<std::string> argv) {
    Node n;
    n.name = name;
    n.argv = std::move(argv);
    nodes.push_back(std::move(n));
  };
  if (args.serve_discovery) {
    // Fast DDS's own discovery server (Debian fastdds-tools), as server 0 on HOST:PORT
    std::string address;
    int port = 0;
    if (Status s = ParseHostPort(discovery_server, &address, &port); !s.ok()) return Fail("run", s, 2);
    add("discovery-server", {"/usr/bin/fast-discovery-server", "-i", "0", "-l", address, "-p",
                             std::to_string(port == 0 ? 11811 : port)});
  }
  auto learner = node_argv("learner");
  learner.insert(learner.end(), {"--run-dir", dir});
  if (resume) learner.push_back("--resume");
  add("learner", learner);
  auto embedder = node_argv("embedder");
  embedder.insert(embedder.end(), {"--map-dir", dir + "/maps"});
  add("embedder", embedder);
  add("labeler", node_argv("labeler"));
  for (int k = 0; k < actors; ++k) {
    auto a = node_argv("actor");
    a.insert(a.end(), {"--id", "actor-" + std::to_string(k), "--index", std::to_string(k)});
    add("actor-" + std::to_string(k), a);
  }

  // the launcher's own view: the learner's status
  dds::ParticipantOptions po;
  po.profile_file = config->dds.profile_file;
  po.profile_name = config->dds.profile;
  po.domain_id = domain;
  po.partition = partition;
  po.name = "launcher";
  po.peers = peers;
  po.discovery_server = discovery_server;
  auto participant = dds::Participant::Create(po);
  if (!participant.ok()) return Fail("run", participant.status());
  auto statuses = dds::Reader<msg::NodeStatus>::Create(participant->get());
  if (!statuses.ok()) return Fail("run", statuses.status());

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  for (Node& n : nodes) {
    auto p = ChildProcess::Start(n.argv, dir + "/logs/" + n.name + ".log", dir);
    if (!p.ok()) {
      StopAll(&nodes);
      return Fail("run", p.status());
    }
    n.process = std::move(*p);
    n.started = Clock::now();
    if (n.name == "discovery-server") std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  std::printf("run: %s %s: learner, embedder, %s labeler, %d actor(s) on DDS domain %d, "
              "partition %s\nrun: folder %s (logs in logs/)\n",
              resume ? "resuming" : "started", config->env.name.c_str(),
              config->labeler.kind.c_str(), actors, domain, partition.c_str(), dir.c_str());
  std::fflush(stdout);

  Progress progress;
  PageAddress page(dir + "/logs/labeler.log");
  const bool human = config->labeler.kind == "human";
  const auto start = Clock::now();
  auto last_print = start;
  int exit_code = 0;
  for (;;) {
    msg::NodeStatus s;
    while ((*statuses)->TakeNext(&s)) progress.Update(s);
    if (human) page.Poll();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (std::chrono::duration<double>(Clock::now() - last_print).count() >= args.status_every_s) {
      progress.Print(elapsed);
      last_print = Clock::now();
    }
    if (interrupted.load()) {
      std::printf("run: interrupted: stopping every node (resume with clrvis run --resume %s)\n",
                  dir.c_str());
      std::fflush(stdout);
      StopAll(&nodes);
      return 130;
    }
    bool done = false;
    for (Node& n : nodes) {
      const std::optional<int> status = n.process.Poll();
      if (!status) continue;
      if (n.name == "learner") {
        done = true;
        if (*status != 0) {
          std::fprintf(stderr,
                       "run: the learner stopped (%s); see %s/logs/learner.log. Continue with: "
                       "clrvis run --resume %s\n",
                       DescribeExit(*status).c_str(), dir.c_str(), dir.c_str());
          exit_code = 1;
        }
      } else if (n.name.rfind("actor-", 0) == 0 && *status == 0) {
        continue;  // it heard that the learner finished: the learner's exit follows
      } else if (n.name.rfind("actor-", 0) == 0) {
        // an actor is replaceable: start it again, it takes the newest weights
        std::printf("run: %s stopped (%s); starting it again\n", n.name.c_str(),
                    DescribeExit(*status).c_str());
        std::fflush(stdout);
        if (std::chrono::duration<double>(Clock::now() - n.started).count() < 2) {
          std::this_thread::sleep_for(std::chrono::seconds(1));  // no restart storm
        }
        auto p = ChildProcess::Start(n.argv, dir + "/logs/" + n.name + ".log", dir);
        if (!p.ok()) {
          Fail("run", p.status());
          done = true;
          exit_code = 1;
          break;
        }
        n.process = std::move(*p);
        n.started = Clock::now();
        ++n.restarts;
      } else {
        std::fprintf(stderr,
                     "run: the %s stopped (%s); see %s/logs/%s.log. Continue with: clrvis run "
                     "--resume %s\n",
                     n.name.c_str(), DescribeExit(*status).c_str(), dir.c_str(), n.name.c_str(),
                     dir.c_str());
        done = true;
        exit_code = 1;
      }
    }
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  StopAll(&nodes);
  if (exit_code == 0) {
    std::printf("run: finished in %.0f s: %s/metrics.csv (per round), curve.csv (per update)\n",
                std::chrono::duration<double>(Clock::now() - start).count(), dir.c_str());
  }
  return exit_code;
}

}  // namespace

void AddRunCommand(CLI::App* app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app->add_subcommand(
      "run", "A whole run on this machine: learner, embedder, labeler and actors as separate "
             "processes over DDS, supervised, with progress; Ctrl-C stops it, --resume continues");
  cmd->add_option("config", args->config, "run config (deploy/configs/ENV.yaml)");
  cmd->add_option("--out", args->out, "run folder (default runs/ENV-TIMESTAMP)");
  cmd->add_option("--resume", args->resume, "continue the run in this folder");
  cmd->add_option("--actors", args->actors, "actor processes (overrides actors.count)");
  cmd->add_option("--domain", args->domain, "DDS domain (overrides dds.domain_id)");
  cmd->add_option("--partition", args->partition,
                  "DDS partition of the run (default: a random one, so runs never mix); tools "
                  "that join the run use it");
  cmd->add_option("--peers", args->peers, "hosts to discover by unicast (overrides dds.peers)")
      ->delimiter(',');
  cmd->add_option("--discovery-server", args->discovery_server,
                  "HOST:PORT of a Fast DDS discovery server every node uses");
  cmd->add_flag("--serve-discovery", args->serve_discovery,
                "also start that discovery server (fast-discovery-server) as part of the run");
  cmd->add_option("--status-every", args->status_every_s, "seconds between progress lines")
      ->capture_default_str();
  cmd->callback([args] {
    if (args->config.empty() == args->resume.empty()) {
      ExitCode() = Fail("run", InvalidArgument("give a CONFIG or --resume RUNDIR (not both)"), 2);
      return;
    }
    ExitCode() = Launch(*args);
  });
}

}  // namespace clrvis::cli
