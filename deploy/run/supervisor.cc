#include "deploy/run/supervisor.h"

#include <signal.h>

#include <cstdio>
#include <thread>

#include "core/shm_cleanup.h"

namespace clrvis::cli {

ExitAction OnNodeExit(NodeRole role, int status) {
  switch (role) {
    case NodeRole::kLearner:
      return status == 0 ? ExitAction::kRunFinished : ExitAction::kRunFailed;
    case NodeRole::kActor:
      // exit 0: it heard that the learner finished; else it is replaceable
      return status == 0 ? ExitAction::kNothing : ExitAction::kRestart;
    case NodeRole::kEmbedder:
    case NodeRole::kLabeler:
      // its discovery stalled: it has done nothing yet (core/dds/peer_watch.h), start it again
      return status == kExitDiscoveryStalled ? ExitAction::kRestart : ExitAction::kRunFailed;
    case NodeRole::kDiscoveryServer:
      return ExitAction::kRunFailed;
  }
  return ExitAction::kRunFailed;
}

Status Supervisor::StartNode(Node* node) {
  ChildOptions o;
  o.argv = node->spec.argv;
  o.extra_env = node->spec.env;
  o.log_file = LogPath(run_, node->spec);
  o.cwd = run_.dir;
  CLRVIS_ASSIGN_OR_RETURN(node->process, ChildProcess::Start(o));
  node->started = Clock::now();
  return Status::Ok();
}

Status Supervisor::Start() {
  for (const NodeSpec& spec : nodes_) {
    running_.push_back(Node{spec, ChildProcess(), 0, Clock::now()});
    CLRVIS_RETURN_IF_ERROR(StartNode(&running_.back()));
    if (spec.role == NodeRole::kDiscoveryServer) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
  }
  return Status::Ok();
}

Supervisor::Outcome Supervisor::Poll() {
  Outcome outcome;
  for (Node& n : running_) {
    const std::optional<int> status = n.process.Poll();
    if (!status) continue;
    switch (OnNodeExit(n.spec.role, *status)) {
      case ExitAction::kNothing:
        continue;
      case ExitAction::kRestart: {
        std::printf("run: %s stopped (%s); starting it again\n", n.spec.name.c_str(),
                    DescribeExit(*status).c_str());
        std::fflush(stdout);
        if (Clock::now() - n.started < std::chrono::seconds(2)) {
          std::this_thread::sleep_for(std::chrono::seconds(1));  // no restart storm
        }
        // the segments it held in /dev/shm, before its replacement adds more; its port files
        // stay while the run lives (the others still send to those ports: rtps_ports.h)
        CleanDeadNodesShm(ShmZombies::kSegments);
        if (Status s = StartNode(&n); !s.ok()) {
          std::fprintf(stderr, "run: %s cannot be started again: %s\n", n.spec.name.c_str(),
                       s.ToString().c_str());
          return {true, true, n.spec.name, *status};
        }
        ++n.restarts;
        continue;
      }
      case ExitAction::kRunFinished:
        if (!outcome.over) outcome = {true, false, n.spec.name, *status};
        continue;
      case ExitAction::kRunFailed:
        outcome = {true, true, n.spec.name, *status};
        continue;
    }
  }
  return outcome;
}

void Supervisor::Stop() {
  StopNodes();
  CleanDeadNodesShm();  // of a node that was killed, or died before the run stopped
}

void Supervisor::StopNodes() {
  for (Node& n : running_) n.process.Signal(SIGINT);
  for (Node& n : running_) {
    if (!n.process.Wait(std::chrono::seconds(20))) {
      std::fprintf(stderr, "run: %s did not stop in 20 s: killed\n", n.spec.name.c_str());
      n.process.Signal(SIGKILL);
      n.process.Wait(std::chrono::seconds(5));
    }
  }
}

void CleanDeadNodesShm(ShmZombies which) {
  // at least 2 s old: a participant starting elsewhere has locked its files by then
  const ShmCleanup c = CleanStaleShm(2.0, "/dev/shm", which);
  if (c.removed.empty()) return;
  std::printf(
      "run: removed %zu shared-memory file(s) that dead DDS participants left in "
      "/dev/shm\n",
      c.removed.size());
  std::fflush(stdout);
}

int Supervisor::restarts(const std::string& node) const {
  for (const Node& n : running_) {
    if (n.spec.name == node) return n.restarts;
  }
  return 0;
}

}  // namespace clrvis::cli
