// An experiment's jobs run the ways a cluster runs them (docs/experiment.md): planned with
// `clrvis experiment --plan`, its lines run by GNU parallel two at a time, or by a one-node Slurm
// (slurmctld and slurmd on this machine, a slurm.conf written here) as a job array, then
// `--collect`ed: results.csv, summary.csv, maps.csv, report.md and the figures are the bytes of the
// same experiment run on one machine. What must be refused is, and changes nothing: a line of
// another plan, a second runner of a job, a collect with other options, a job folder of another
// build, a finished job with its results missing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "core/folder_lock.h"
#include "core/host_name.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

// the files a collect writes that depend on the jobs' results alone (the figures too: gnuplot
// and the end-behaviour strip draw the same pixels from the same inputs)
const char* kSameBytes[] = {"results.csv",
                            "summary.csv",
                            "report.md",
                            "maps.csv",
                            "oracle_line.csv",
                            "methods.txt",
                            "return_vs_human_seconds.png",
                            "return_vs_env_steps.png",
                            "tsne_progression.png",
                            "end_behaviour.png"};

// `clrvis ARGS` to its end (within `timeout`), its output in LOG; its exit code
int Clrvis(const std::string& args, const std::string& log, std::chrono::seconds timeout = 600s) {
  auto p = testing::StartClrvis(args, log);
  if (!p) return -1;
  const std::optional<int> code = p->Wait(timeout);
  return code ? *code : -1;
}

// `sh -c COMMAND` to its end, its output in LOG; its exit code
int Shell(const std::string& command, const std::string& log, std::chrono::seconds timeout = 900s,
          std::vector<std::string> env = {}) {
  ChildOptions o;
  o.argv = {"/bin/sh", "-c", command};
  o.log_file = log;
  o.extra_env = std::move(env);
  auto p = ChildProcess::Start(o);
  if (!p.ok()) return -1;
  const std::optional<int> code = p->Wait(timeout);
  return code ? *code : -1;
}

class ClusterExperimentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = testing::TinyExperiment(::testing::UnitTest::GetInstance()->current_test_info()->name(),
                                    /*rounds=*/2);
    options_ = " --seeds 1 --no-oracle";
    // the one-machine experiment the others must match
    ASSERT_EQ(Clrvis("experiment " + Config() + options_ + " --jobs 2 --out " + base_ + "/here",
                     base_ + "/here.log"),
              0)
        << ReadFile(base_ + "/here.log");
  }
  std::string Config() const { return base_ + "/reacher.yaml"; }
  // plans the experiment into OUT; the plan file's lines
  std::vector<std::string> Plan(const std::string& out) {
    const std::string log = out + ".plan.log";
    EXPECT_EQ(
        Clrvis("experiment " + Config() + options_ + " --out " + out + " --plan " + out + ".plan",
               log),
        0)
        << ReadFile(log);
    return testing::ReadLines(out + ".plan");
  }
  void ExpectSameBytesAsHere(const std::string& out) {
    for (const char* file : kSameBytes) {
      const std::string here = ReadFile(base_ + "/here/" + file);
      EXPECT_FALSE(here.empty()) << file;
      EXPECT_EQ(ReadFile(out + "/" + file), here) << file;
    }
  }
  std::string base_, options_;
};

TEST_F(ClusterExperimentTest, APlanRunByGnuParallelCollectsToTheOneMachineBytes) {
  const std::string out = base_ + "/parallel";
  const std::vector<std::string> lines = Plan(out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find(" experiment --from '" + out + "' --plan-id "), std::string::npos)
      << lines[0];
  EXPECT_NE(lines[0].find(" --job clrvis-s0  # seed 0 · clrvis · 2 rounds, 10240 env steps"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[1].find(" --job drlhp-s0 "), std::string::npos) << lines[1];
  EXPECT_NE(ReadFile(out + "/plan.json").find("\"digest\""), std::string::npos);

  // a line of another plan (its id not the folder's) is refused and runs nothing
  std::string stale = lines[0];
  const size_t id = stale.find("--plan-id ") + 10;
  stale.replace(id, 12, "000000000000");
  EXPECT_EQ(Shell(stale, base_ + "/stale.log"), 2);
  EXPECT_NE(ReadFile(base_ + "/stale.log").find("it was planned again since"), std::string::npos)
      << ReadFile(base_ + "/stale.log");
  EXPECT_NE(::access((out + "/jobs/clrvis-s0/run").c_str(), F_OK), 0);

  // a second runner of a job is refused while the first holds it
  {
    auto held = FolderLock::Acquire(out + "/jobs/clrvis-s0");
    ASSERT_TRUE(held.ok()) << held.status().ToString();
    EXPECT_EQ(Shell(lines[0], base_ + "/second.log"), 2);  // refused, as a stale line
    EXPECT_NE(ReadFile(base_ + "/second.log").find("job clrvis-s0 is being run already"),
              std::string::npos)
        << ReadFile(base_ + "/second.log");
  }

  // GNU parallel, two at a time, then the collect
  ASSERT_EQ(Shell("parallel --will-cite -j 2 :::: '" + out + ".plan'", base_ + "/parallel.log"), 0)
      << ReadFile(base_ + "/parallel.log");
  ASSERT_EQ(Clrvis("experiment --from " + out + " --collect", base_ + "/collect.log"), 0)
      << ReadFile(base_ + "/collect.log");
  ExpectSameBytesAsHere(out);
  const std::string jobs = ReadFile(out + "/jobs.csv");
  EXPECT_EQ(jobs.rfind("job,method,seed,host,seconds\nclrvis-s0,clrvis,0,", 0), 0u) << jobs;

  // a line run again: the job is done, nothing runs
  EXPECT_EQ(Shell(lines[0], base_ + "/again.log"), 0);
  EXPECT_NE(ReadFile(base_ + "/again.log").find("clrvis-s0 was done already"), std::string::npos)
      << ReadFile(base_ + "/again.log");

  // refused, and nothing the collect wrote changes: a collect with other options, a job folder
  // of another build, a finished job whose results are gone
  const std::string results = ReadFile(out + "/results.csv");
  EXPECT_EQ(Clrvis("experiment " + Config() + " --seeds 2 --no-oracle --out " + out + " --collect",
                   base_ + "/other.log"),
            2);
  EXPECT_NE(ReadFile(base_ + "/other.log").find("was planned with another config or options"),
            std::string::npos)
      << ReadFile(base_ + "/other.log");
  const std::string done_path = out + "/jobs/drlhp-s0/DONE", done = ReadFile(done_path);
  std::string other_build = done;
  other_build.replace(other_build.find("\"commit\": \"") + 11, 0, "other-");
  std::ofstream(done_path) << other_build;
  EXPECT_EQ(Clrvis("experiment --from " + out + " --collect", base_ + "/build.log"), 2);
  EXPECT_NE(ReadFile(base_ + "/build.log")
                .find("the finished job drlhp-s0 was run by another build (commit other-"),
            std::string::npos)
      << ReadFile(base_ + "/build.log");
  std::ofstream(done_path) << done;
  const std::string metrics = out + "/jobs/drlhp-s0/run/metrics.csv";
  ASSERT_EQ(std::rename(metrics.c_str(), (metrics + ".away").c_str()), 0);
  EXPECT_EQ(Clrvis("experiment --from " + out + " --collect", base_ + "/half.log"), 2);
  EXPECT_NE(ReadFile(base_ + "/half.log").find("the finished job drlhp-s0 has no "),
            std::string::npos)
      << ReadFile(base_ + "/half.log");
  EXPECT_EQ(ReadFile(out + "/results.csv"), results);
}

// A one-node Slurm on this machine: slurmctld and slurmd in the foreground, no authentication
// between them (auth/none: both are this test's, on 127.0.0.1), no cgroups. Its state and spool
// are in a short folder of /tmp: slurmstepd makes Unix sockets in the spool, whose paths may
// not exceed 108 bytes (a longer one fails each launch with EAGAIN).
class OneNodeSlurm {
 public:
  explicit OneNodeSlurm(const std::string& dir) : dir_(dir) {
    char spool[] = "/tmp/clrvis-slurm-XXXXXX";
    if (::mkdtemp(spool) != nullptr) spool_ = spool;
  }
  ~OneNodeSlurm() {
    if (slurmd_.running()) slurmd_.Signal(SIGTERM), slurmd_.Wait(20s);
    if (slurmctld_.running()) slurmctld_.Signal(SIGTERM), slurmctld_.Wait(20s);
    if (!spool_.empty()) std::system(("rm -rf '" + spool_ + "'").c_str());
  }
  std::string conf() const { return dir_ + "/slurm.conf"; }
  // written, started, and its node idle; false (with why in the logs) otherwise
  bool Start() {
    if (spool_.empty()) return false;
    std::system(("mkdir -p " + dir_ + " " + spool_ + "/state " + spool_ + "/spool").c_str());
    const std::string host = HostName();
    const std::string node = host.substr(0, host.find('.'));  // slurmd's short name
    const int port = 17000 + static_cast<int>(getpid() % 2000) * 2;
    std::ofstream(conf()) << "ClusterName=clrvistest\n"
                          << "SlurmctldHost=" << node << "(127.0.0.1)\n"
                          << "SlurmctldPort=" << port << "\nSlurmdPort=" << port + 1 << "\n"
                          << "AuthType=auth/none\nCredType=cred/none\n"
                          << "SlurmUser=root\nSlurmdUser=root\n"
                          << "StateSaveLocation=" << spool_ << "/state\n"
                          << "SlurmdSpoolDir=" << spool_ << "/spool\n"
                          << "SlurmctldPidFile=" << dir_ << "/slurmctld.pid\n"
                          << "SlurmdPidFile=" << dir_ << "/slurmd.pid\n"
                          << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
                          << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
                          << "JobAcctGatherType=jobacct_gather/none\n"
                          << "AccountingStorageType=accounting_storage/none\n"
                          << "MpiDefault=none\nReturnToService=2\nSchedulerType=sched/builtin\n"
                          << "NodeName=" << node << " NodeAddr=127.0.0.1 CPUs=2 RealMemory=2000 "
                          << "State=UNKNOWN\n"
                          << "PartitionName=test Nodes=" << node
                          << " Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES\n";
    auto start = [&](const std::string& daemon, ChildProcess* p) {
      ChildOptions o;
      o.argv = {"/usr/sbin/" + daemon, "-D", "-f", conf()};
      if (daemon == "slurmctld") o.argv.push_back("-c");  // no state of an earlier run
      o.log_file = dir_ + "/" + daemon + ".log";
      auto started = ChildProcess::Start(o);
      if (!started.ok()) return false;
      *p = std::move(*started);
      return true;
    };
    if (!start("slurmctld", &slurmctld_) || !start("slurmd", &slurmd_)) return false;
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (Shell("sinfo -h -o %t | grep -qx idle", dir_ + "/sinfo.log", 20s,
                {"SLURM_CONF=" + conf()}) == 0) {
        return true;
      }
      std::this_thread::sleep_for(500ms);
    }
    return false;
  }

 private:
  std::string dir_, spool_;
  ChildProcess slurmctld_, slurmd_;
};

TEST_F(ClusterExperimentTest, APlanRunAsASlurmJobArrayCollectsToTheOneMachineBytes) {
  OneNodeSlurm slurm(base_ + "/slurm");
  ASSERT_TRUE(slurm.Start()) << ReadFile(base_ + "/slurm/slurmctld.log")
                             << ReadFile(base_ + "/slurm/slurmd.log");
  const std::string out = base_ + "/slurm-out";
  const std::vector<std::string> lines = Plan(out);
  ASSERT_EQ(lines.size(), 2u);
  const std::string script = std::string(CLRVIS_SOURCE_DIR) + "/deploy/cluster/experiment.sbatch";
  // a task whose launch fails fails at once (--no-requeue: not held for ever)
  ASSERT_EQ(Shell("sbatch --wait --no-requeue --array=0-1%2 --output='" + base_ +
                      "/task-%a.out' '" + script + "' '" + out + ".plan'",
                  base_ + "/sbatch.log", 600s, {"SLURM_CONF=" + slurm.conf()}),
            0)
      << ReadFile(base_ + "/sbatch.log") << ReadFile(base_ + "/task-0.out")
      << ReadFile(base_ + "/task-1.out") << ReadFile(base_ + "/slurm/slurmd.log");
  EXPECT_NE(ReadFile(base_ + "/task-1.out").find("drlhp-s0 done in "), std::string::npos)
      << ReadFile(base_ + "/task-1.out");
  ASSERT_EQ(Clrvis("experiment --from " + out + " --collect", base_ + "/collect.log"), 0)
      << ReadFile(base_ + "/collect.log");
  ExpectSameBytesAsHere(out);
}

}  // namespace
}  // namespace clrvis
