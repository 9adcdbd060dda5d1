// Supervisor: the nodes of a `clrvis run` as child processes (core/child_process.h), and what
// the run does when one of them ends (OnNodeExit):
//   the learner, exit 0         the run is finished
//   the learner, otherwise      the run failed (`clrvis run --resume` continues it)
//   an actor, exit 0            nothing: it heard that the learner finished; the learner's exit
//                               follows
//   an actor, otherwise         it is started again (it takes the newest weights, which are
//                               transient-local), a second later if it lived under two seconds
//   the embedder or labeler,    it is started again (its discovery stalled: a role it works
//     exit 75                   with never matched after a few participants; cmd_nodes.cc;
//                               the labeler makes its new participants itself and waits on)
//   any other node              the run failed
// Stop() sends every node SIGINT and kills one that has not stopped within 20 s. A dead node's
// shared-memory segments (Fast DDS's, in /dev/shm) are removed before it is started again, its
// port files when the run stops (CleanDeadNodesShm): the living nodes keep sending to the dead
// one's ports, and a port file left keeps its replacement off its participant id
// (core/dds/rtps_ports.h). Not thread-safe.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "core/child_process.h"
#include "core/shm_cleanup.h"
#include "deploy/run/run_folder.h"

namespace clrvis::cli {

// A node's exit code when its discovery stalled (EX_TEMPFAIL: try again).
inline constexpr int kExitDiscoveryStalled = 75;

enum class ExitAction { kRunFinished, kRunFailed, kNothing, kRestart };
ExitAction OnNodeExit(NodeRole role, int status);

// Removes the shared-memory files no living DDS participant holds (core/shm_cleanup.h): a
// killed node's, this run's or an earlier one's (only their segments, with kSegments); says how
// many it removed.
void CleanDeadNodesShm(ShmZombies which = ShmZombies::kSegmentsAndPorts);

class Supervisor {
 public:
  Supervisor(RunFolder run, std::vector<NodeSpec> nodes)
      : run_(std::move(run)), nodes_(std::move(nodes)) {}
  ~Supervisor() { Stop(); }

  // Starts every node in order (the discovery server is given 300 ms to listen).
  Status Start();

  struct Outcome {
    bool over = false;  // the run is finished or failed
    bool failed = false;
    std::string node;  // the node whose exit decided it
    int exit_status = 0;
  };
  // Reaps the nodes that ended and acts on each; never blocks (but for a restart's second).
  Outcome Poll();

  void Stop();
  // Stop() without the shared-memory clean-up, for a caller whose own participant is still
  // up: it deletes it first, then calls CleanDeadNodesShm() (files are cleaned after every
  // participant that could use them is gone).
  void StopNodes();
  int restarts(const std::string& node) const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Node {
    NodeSpec spec;
    ChildProcess process;
    int restarts = 0;
    Clock::time_point started;
  };
  Status StartNode(Node* node);

  RunFolder run_;
  std::vector<NodeSpec> nodes_;
  std::vector<Node> running_;
};

}  // namespace clrvis::cli
