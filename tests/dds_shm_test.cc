// A participant that exchanged data over shared memory and was destroyed normally leaves
// nothing in /dev/shm; one killed leaves files that CleanStaleShm removes. Runs alone
// (SERIAL): it watches a machine-wide directory.
#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "core/dds/endpoint.h"
#include "core/shm_cleanup.h"
#include "tests/support/processes.h"
#include "tests/support/samples.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

std::unique_ptr<dds::Participant> MakeParticipant(int domain) {
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.partition = testing::UniquePartition();
  auto p = dds::Participant::Create(options);
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? std::move(p).value() : nullptr;
}

// The /dev/shm files (names) process `pid` has open or mapped: its own, not those of other
// tests running at the same time.
std::set<std::string> ShmFilesOf(pid_t pid) {
  std::set<std::string> files;
  const std::string prefix = "/dev/shm/";
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  for (std::string line; std::getline(maps, line);) {
    const size_t at = line.find(prefix);
    if (at != std::string::npos) files.insert(line.substr(at + prefix.size()));
  }
  const std::string fds = "/proc/" + std::to_string(pid) + "/fd";
  if (DIR* d = opendir(fds.c_str())) {
    while (const dirent* e = readdir(d)) {
      char target[4096] = {};
      const ssize_t n = readlink((fds + "/" + e->d_name).c_str(), target, sizeof(target) - 1);
      const std::string t(target, n > 0 ? static_cast<size_t>(n) : 0);
      if (t.rfind(prefix, 0) == 0) files.insert(t.substr(prefix.size()));
    }
    closedir(d);
  }
  return files;
}

std::set<std::string> ShmFiles() {
  std::set<std::string> files;
  if (DIR* dir = opendir("/dev/shm")) {
    while (dirent* e = readdir(dir)) {
      const std::string name = e->d_name;
      if (name.find("fastrtps") != std::string::npos) files.insert(name);
    }
    closedir(dir);
  }
  return files;
}

// A participant that exchanged data and was destroyed normally leaves no segment behind.
TEST(DdsShmTest, NormalTeardownLeavesNoSharedMemoryFiles) {
  const std::set<std::string> before = ShmFiles();
  std::set<std::string> ours;  // the files the two participants made
  {
    const int domain = testing::UniqueDomainId() + 3;
    auto a = MakeParticipant(domain);
    auto b = MakeParticipant(domain);
    auto writer = dds::Writer<msg::LabelFrame>::Create(a.get());
    auto reader = dds::Reader<msg::LabelFrame>::Create(b.get());
    ASSERT_TRUE(writer.ok() && reader.ok());
    ASSERT_TRUE((*writer)->WaitForReaders(1, 20s).ok());
    ASSERT_TRUE((*writer)->Write(testing::SampleLabelFrame(1)).ok());
    msg::LabelFrame got;
    ASSERT_TRUE((*reader)->TakeWithin(20s, &got).ok());
    // the profile's shared-memory transport is really in use while the participants live;
    // the files judged are this process's own (another suite may make its own meanwhile)
    ours = ShmFilesOf(getpid());
    for (auto f = ours.begin(); f != ours.end();) f = before.count(*f) ? ours.erase(f) : ++f;
    EXPECT_FALSE(ours.empty());
  }
  std::set<std::string> left;
  for (const auto& f : ShmFiles()) {
    if (ours.count(f) != 0) left.insert(f);
  }
  std::string names;
  for (const auto& f : left) names += f + " ";
  EXPECT_TRUE(left.empty()) << "left in /dev/shm: " << names;
}

// A participant's process killed with SIGKILL leaves its segments and ports; CleanStaleShm (what
// the launcher runs before restarting a node and when a run starts or stops) removes all of
// them and nothing a living participant holds. The living one is on another domain than the
// killed one, so that it never opened the dead one's port: removing a port a living participant
// of this process sends to races Fast DDS's own threads (seen once: this test's process died of
// SIGSEGV), which is why the launcher's own participant uses no shared memory.
TEST(DdsShmTest, AKilledParticipantsFilesAreCleanedAndALivingOnesKept) {
  const int domain = testing::UniqueDomainId() + 5;
  const std::set<std::string> none = ShmFiles();
  auto alive = MakeParticipant(domain);  // ours, living through the clean-up
  auto reader = dds::Reader<msg::PolicyWeights>::Create(alive.get());
  ASSERT_TRUE(reader.ok());
  const std::set<std::string> before = ShmFiles();
  std::set<std::string> ours;  // this process's own (another may make and remove its own)
  for (const auto& f : ShmFilesOf(getpid())) {
    if (none.count(f) == 0) ours.insert(f);
  }
  ASSERT_FALSE(ours.empty());
  auto peer = testing::StartProcess({testing::BuiltProgram("tests/dds_peer"), "latest",
                                     std::to_string(domain + 1), testing::UniquePartition()});
  ASSERT_TRUE(peer.has_value());
  std::set<std::string> peers;
  for (int i = 0; i < 200 && peers.empty(); ++i) {
    std::this_thread::sleep_for(100ms);
    for (const auto& f : ShmFiles()) {
      if (before.count(f) == 0 && f.find("_el") != std::string::npos) peers.insert(f);
    }
  }
  ASSERT_FALSE(peers.empty()) << "the peer made no shared-memory segment";
  std::this_thread::sleep_for(500ms);  // its files complete
  // the peer's own files (other tests may make theirs meanwhile: not this test's to judge)
  const std::set<std::string> its = ShmFilesOf(peer->pid());
  peer->Signal(SIGKILL);
  ASSERT_TRUE(peer->Wait(10s).has_value());
  std::set<std::string> zombies;
  for (const auto& f : ShmFiles()) {
    if (before.count(f) == 0 && its.count(f) != 0) zombies.insert(f);
  }
  ASSERT_FALSE(zombies.empty());  // SIGKILL left them
  const ShmCleanup c = CleanStaleShm(0);
  const std::set<std::string> removed(c.removed.begin(), c.removed.end());
  for (const auto& f : zombies) EXPECT_EQ(removed.count(f), 1u) << f << " was left";
  const std::set<std::string> after = ShmFiles();
  for (const auto& f : zombies) EXPECT_EQ(after.count(f), 0u) << f;
  // the living participant's segment and ports are kept
  for (const auto& f : ours) EXPECT_EQ(after.count(f), 1u) << f << " removed";
}

}  // namespace
}  // namespace clrvis
