// The folder of a run and its nodes: a new run copies its config and writes launch.json, a
// resumed one reads them back (overrides winning), a folder that holds a run is not reused,
// and every node gets the run's domain, partition, discovery settings and status file.
#include "deploy/run/run_folder.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>

#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "core/files.h"
#include "deploy/security/keystore.h"

namespace clrvis::cli {
namespace {

class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/run_folder_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
    config_ = base_ + "/config.yaml";
    std::ofstream(config_) << "env: {name: swimmer}\nactors: {count: 3}\ndds: {domain_id: 7}\n";
  }
  bool Has(const std::vector<std::string>& argv, const std::string& flag,
           const std::string& value) {
    const auto it = std::find(argv.begin(), argv.end(), flag);
    return it != argv.end() && it + 1 != argv.end() && *(it + 1) == value;
  }
  std::string base_, config_;
};

TEST_F(RunFolderTest, ANewRunAndItsNodes) {
  RunRequest r;
  r.config = config_;
  r.out = base_ + "/run";
  r.dds.partition = "p-1";
  auto run = OpenRunFolder(r);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_FALSE(run->resumed);
  EXPECT_EQ(run->actors, 3);
  EXPECT_EQ(run->dds.domain_id, 7);
  EXPECT_EQ(run->config.env.name, "swimmer");
  EXPECT_EQ(access((run->dir + "/launch.json").c_str(), F_OK), 0);
  EXPECT_EQ(run->config_path, run->dir + "/config.yaml");
  auto nodes = PlanNodes(*run, "/bin/clrvis", false);
  ASSERT_TRUE(nodes.ok());
  ASSERT_EQ(nodes->size(), 6u);  // learner, embedder, labeler, 3 actors
  EXPECT_EQ((*nodes)[0].role, NodeRole::kLearner);
  EXPECT_EQ((*nodes)[5].name, "actor-2");
  for (const NodeSpec& n : *nodes) {
    SCOPED_TRACE(n.name);
    EXPECT_EQ(n.argv[0], "/bin/clrvis");
    EXPECT_TRUE(Has(n.argv, "--domain", "7"));
    // the partition by the environment, never argv (which every local user can read)
    EXPECT_FALSE(Has(n.argv, "--partition", "p-1"));
    EXPECT_NE(std::find(n.env.begin(), n.env.end(), "CLRVIS_PARTITION=p-1"), n.env.end());
    EXPECT_EQ(std::find(n.argv.begin(), n.argv.end(), "--run-id"), n.argv.end());
    EXPECT_NE(std::find(n.env.begin(), n.env.end(), "CLRVIS_RUN_ID=" + run->dds.run_id),
              n.env.end());
    EXPECT_TRUE(Has(n.argv, "--config", run->config_path));
    EXPECT_TRUE(Has(n.argv, "--status-file", run->dir + "/logs/" + n.name + ".status.json"));
  }
  EXPECT_TRUE(Has((*nodes)[0].argv, "--run-dir", run->dir));
  EXPECT_TRUE(Has((*nodes)[1].argv, "--map-dir", run->dir + "/maps"));
  EXPECT_TRUE(Has((*nodes)[1].argv, "--checkpoint", run->dir + "/embedder.ckpt"));
  EXPECT_TRUE(Has((*nodes)[5].argv, "--id", "actor-2"));
  EXPECT_EQ(LogPath(*run, (*nodes)[2]), run->dir + "/logs/labeler.log");
  // the folder holds a run now
  EXPECT_EQ(OpenRunFolder(r).status().code(), StatusCode::kAlreadyExists);
}

// What other local users may see of a run: nothing. Its folder is 0700, what says its id and
// partition 0600; a folder of another user's, or a symbolic link, is not written into.
TEST_F(RunFolderTest, ARunFolderIsItsUsersAlone) {
  RunRequest r;
  r.config = config_;
  r.out = base_ + "/run";
  auto run = OpenRunFolder(r);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  struct stat st {};
  ASSERT_EQ(::stat(r.out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  for (const char* file : {"launch.json", "config.yaml"}) {
    ASSERT_EQ(::stat((r.out + "/" + file).c_str(), &st), 0) << file;
    EXPECT_EQ(st.st_mode & 0777, 0600u) << file;
  }

  ASSERT_EQ(::mkdir((base_ + "/elsewhere").c_str(), 0755), 0);
  ASSERT_EQ(::symlink((base_ + "/elsewhere").c_str(), (base_ + "/link").c_str()), 0);
  r.out = base_ + "/link";
  Status s = OpenRunFolder(r).status();
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("symbolic link"), std::string::npos) << s.ToString();
  if (::geteuid() == 0) {  // a folder of another user's (only root can make one here)
    ASSERT_EQ(::mkdir((base_ + "/theirs").c_str(), 0777), 0);
    ASSERT_EQ(::chown((base_ + "/theirs").c_str(), 65534, 65534), 0);
    r.out = base_ + "/theirs";
    s = OpenRunFolder(r).status();
    EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(s.message().find("belongs to user 65534"), std::string::npos) << s.ToString();
    EXPECT_FALSE(PathExists(base_ + "/theirs/launch.json"));
  }
  EXPECT_FALSE(PathExists(base_ + "/elsewhere/launch.json"));
}

TEST_F(RunFolderTest, AResumedRunReadsItsLaunchBack) {
  RunRequest r;
  r.config = config_;
  r.out = base_ + "/run";
  r.actors = 2;
  r.dds.domain_id = 9;
  r.dds.insecure = true;  // the config's other actors join from other hosts, without security
  ASSERT_TRUE(OpenRunFolder(r).ok());
  RunRequest again;
  again.resume = base_ + "/run";
  auto run = OpenRunFolder(again);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_TRUE(run->resumed);
  EXPECT_EQ(run->actors, 2);
  EXPECT_EQ(run->dds.domain_id, 9);
  EXPECT_FALSE(run->dds.partition.empty());  // a new random one
  auto nodes = PlanNodes(*run, "/bin/clrvis", false);
  ASSERT_TRUE(nodes.ok());
  EXPECT_NE(std::find((*nodes)[0].argv.begin(), (*nodes)[0].argv.end(), "--resume"),
            (*nodes)[0].argv.end());
  // while this process has the folder, a second resume is refused, naming the holder
  again.actors = 1;
  const auto second = OpenRunFolder(again);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(second.status().message().find("in use by pid " + std::to_string(getpid())),
            std::string::npos)
      << second.status().ToString();
  run->lock.reset();                           // the lock goes with the RunFolder
  EXPECT_EQ(OpenRunFolder(again)->actors, 1);  // an override wins
}

TEST_F(RunFolderTest, MistakesAreClearErrors) {
  RunRequest none;
  EXPECT_EQ(OpenRunFolder(none).status().code(), StatusCode::kInvalidArgument);
  RunRequest missing;
  missing.resume = base_ + "/nothing";
  EXPECT_NE(OpenRunFolder(missing).status().message().find("launch.json"), std::string::npos);
  RunRequest serve;
  serve.config = config_;
  serve.out = base_ + "/serve";
  serve.serve_discovery = true;
  EXPECT_NE(OpenRunFolder(serve).status().message().find("--discovery-server"), std::string::npos);
  RunRequest with_server = serve;
  with_server.out = base_ + "/served";
  with_server.dds.discovery_server = "127.0.0.1:11900";
  EXPECT_NE(OpenRunFolder(with_server).status().message().find("--insecure"), std::string::npos);
  with_server.dds.insecure = true;
  auto run = OpenRunFolder(with_server);
  ASSERT_TRUE(run.ok());
  auto nodes = PlanNodes(*run, "/bin/clrvis", true);
  ASSERT_TRUE(nodes.ok());
  EXPECT_EQ((*nodes)[0].role, NodeRole::kDiscoveryServer);
  EXPECT_TRUE(Has((*nodes)[0].argv, "-p", "11900"));
  EXPECT_TRUE(Has((*nodes)[1].argv, "--discovery-server", "127.0.0.1:11900"));
  EXPECT_NE(std::find((*nodes)[1].argv.begin(), (*nodes)[1].argv.end(), "--insecure"),
            (*nodes)[1].argv.end());
}

// A run across hosts is secure unless told otherwise; its keystore goes to every node, is kept
// for --resume, and is checked before anything starts.
TEST_F(RunFolderTest, ARunAcrossHostsNeedsAKeystoreOrInsecure) {
  RunRequest peers;
  peers.config = config_;
  peers.out = base_ + "/peers";
  peers.dds.peers = {"10.0.0.2"};
  const Status refused = OpenRunFolder(peers).status();
  EXPECT_EQ(refused.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.message().find("clrvis security init"), std::string::npos)
      << refused.ToString();
  RunRequest remote_actors;  // actors started elsewhere, found by multicast
  remote_actors.config = config_;
  remote_actors.out = base_ + "/remote";
  remote_actors.actors = 0;
  EXPECT_EQ(OpenRunFolder(remote_actors).status().code(), StatusCode::kFailedPrecondition);

  ASSERT_TRUE(InitKeystore(KeystoreAt(base_ + "/keys")).ok());
  peers.dds.keystore = base_ + "/keys";
  auto run = OpenRunFolder(peers);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  auto nodes = PlanNodes(*run, "/bin/clrvis", false);
  ASSERT_TRUE(nodes.ok());
  for (const NodeSpec& n : *nodes)
    EXPECT_TRUE(Has(n.argv, "--keystore", base_ + "/keys")) << n.name;
  run = StatusOr<RunFolder>(InvalidArgument("closed"));  // its lock
  RunRequest resume;
  resume.resume = base_ + "/peers";
  resume.dds.peers = {"10.0.0.2"};
  auto resumed = OpenRunFolder(resume);
  ASSERT_TRUE(resumed.ok()) << resumed.status().ToString();
  EXPECT_EQ(resumed->dds.keystore, base_ + "/keys");
  resumed = StatusOr<RunFolder>(InvalidArgument("closed"));

  RunRequest open_key = peers;  // a key others can read is refused before anything starts
  open_key.out = base_ + "/open";
  ASSERT_EQ(::chmod((base_ + "/keys/identities/actor/key.pem").c_str(), 0640), 0);
  EXPECT_NE(OpenRunFolder(open_key).status().message().find("chmod 600"), std::string::npos);
}

// --permissions-ca: every local identity's permissions for this launch's partition, 0600 in
// RUN/permissions/, each node told its own by its environment; a capture partition is never a
// run's.
TEST_F(RunFolderTest, ARunsPermissionsAreForItsPartitionOnly) {
  ASSERT_TRUE(InitKeystore(KeystoreAt(base_ + "/keys")).ok());
  RunRequest r;
  r.config = config_;
  r.out = base_ + "/run";
  r.dds.keystore = base_ + "/keys";
  r.dds.partition = "p-2";
  r.permissions_ca = base_ + "/keys.ca";
  auto run = OpenRunFolder(r);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  for (const char* identity : {"launcher", "learner", "embedder", "labeler", "actor"}) {
    const std::string file = PermissionsOf(*run, identity);
    EXPECT_EQ(file, run->dir + "/permissions/" + identity + ".p7s");
    struct stat st {};
    ASSERT_EQ(::stat(file.c_str(), &st), 0) << file;
    EXPECT_EQ(st.st_mode & 0777, 0600u) << file;
    auto text = ReadFileUpTo(file, 1 << 20);
    ASSERT_TRUE(text.ok());
    EXPECT_NE(text->find("<partition>p-2</partition>"), std::string::npos) << *text;
    EXPECT_EQ(text->find("<partition>*</partition>"), std::string::npos) << *text;
  }
  auto nodes = PlanNodes(*run, "/bin/clrvis", false);
  ASSERT_TRUE(nodes.ok());
  for (const NodeSpec& n : *nodes) {
    const std::string role = n.role == NodeRole::kActor ? "actor" : n.name;
    EXPECT_NE(std::find(n.env.begin(), n.env.end(),
                        "CLRVIS_PERMISSIONS=" + run->dir + "/permissions/" + role + ".p7s"),
              n.env.end())
        << n.name;
  }
  run = StatusOr<RunFolder>(InvalidArgument("closed"));

  RunRequest capture = r;
  capture.out = base_ + "/capture";
  capture.dds.partition = "capture-p";
  EXPECT_NE(OpenRunFolder(capture).status().message().find("capture partition"), std::string::npos);
  RunRequest no_keystore = r;
  no_keystore.out = base_ + "/plain";
  no_keystore.dds.keystore.clear();
  EXPECT_NE(OpenRunFolder(no_keystore).status().message().find("--permissions-ca"),
            std::string::npos);
  RunRequest other_ca = r;
  other_ca.out = base_ + "/other";
  ASSERT_TRUE(InitKeystore(KeystoreAt(base_ + "/other-keys")).ok());
  other_ca.permissions_ca = base_ + "/other-keys.ca";
  EXPECT_NE(OpenRunFolder(other_ca).status().message().find("permissions CA differs"),
            std::string::npos);
  RunRequest no_run = r;
  no_run.out = base_ + "/no-run";
  no_run.dds.partition = dds::kNoRunPartition;
  EXPECT_NE(OpenRunFolder(no_run).status().message().find("the one of no run"), std::string::npos);
  for (const char* refused : {"/capture", "/plain", "/other", "/no-run"}) {  // nothing written
    EXPECT_FALSE(PathExists(base_ + refused)) << refused;
  }
}

// A keystore whose identities have per-run grants only (`security init --per-run-only`): a run
// of it needs --permissions-ca (said before anything is written), and with it gets its grants.
TEST_F(RunFolderTest, AKeystoreOfPerRunGrantsOnlyNeedsThePermissionsCa) {
  KeystoreOptions keys = KeystoreAt(base_ + "/keys");
  keys.per_run_only = true;
  ASSERT_TRUE(InitKeystore(keys).ok());
  for (const char* identity : {"launcher", "learner", "embedder", "labeler", "actor"}) {
    EXPECT_TRUE(dds::GrantsPerRunOnly(dds::KeystoreFilesOf(keys.dir, identity).permissions).value())
        << identity;
  }
  RunRequest r;
  r.config = config_;
  r.out = base_ + "/run";
  r.dds.keystore = keys.dir;
  const Status refused = OpenRunFolder(r).status();
  EXPECT_NE(refused.message().find("per-run grants only"), std::string::npos) << refused.ToString();
  EXPECT_NE(refused.message().find("--permissions-ca"), std::string::npos);
  EXPECT_FALSE(PathExists(r.out));
  r.permissions_ca = keys.dir + ".ca";
  auto run = OpenRunFolder(r);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  EXPECT_TRUE(PathExists(run->dir + "/permissions/actor.p7s"));
}

}  // namespace
}  // namespace clrvis::cli
