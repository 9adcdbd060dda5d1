// A participant that exchanged data over shared memory and was destroyed normally leaves
// nothing in /dev/shm. Runs alone (SERIAL): it watches a machine-wide directory.
#include <dirent.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/dds/endpoint.h"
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
    // the profile's shared-memory transport is really in use while the participants live
    EXPECT_GT(ShmFiles().size(), before.size());
  }
  std::set<std::string> left;
  for (const auto& f : ShmFiles()) {
    if (before.count(f) == 0) left.insert(f);
  }
  std::string names;
  for (const auto& f : left) names += f + " ";
  EXPECT_TRUE(left.empty()) << "left in /dev/shm: " << names;
}

}  // namespace
}  // namespace clrvis
