#include "core/dds/rtps_ports.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

namespace clrvis::dds {
namespace {

// The well-known ports of the RTPS specification for domain 3: discovery multicast 8150, and
// participant k's metatraffic and user unicast 8160 + 2k and 8161 + 2k.
TEST(RtpsPortsTest, AreTheSpecificationsWellKnownPorts) {
  EXPECT_EQ(DiscoveryMulticastPort(3), 8150);
  EXPECT_EQ(MetatrafficUnicastPort(3, 0), 8160);
  EXPECT_EQ(UserUnicastPort(3, 0), 8161);
  EXPECT_EQ(MetatrafficUnicastPort(3, 5), 8170);
  EXPECT_EQ(UserUnicastPort(0, kParticipantsPerDomain - 1), 7400 + 11 + 2 * 119);
}

// With a dead participant's ports in the domain, an id one of whose unicast ports has a
// listener's lock file — a living participant's or a dead one's — is not taken; the lowest
// other one is. Without one Fast DDS chooses (-1), whatever else is there.
TEST(RtpsPortsTest, AnIdWithAPortLockFileIsNotTakenWhileADeadOnesAreThere) {
  const std::string dir = ::testing::TempDir() + "/rtps_ports_" + std::to_string(getpid());
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0);
  const auto file = [&](int port, const char* tail) {
    return dir + "/fastrtps_port" + std::to_string(port) + tail;
  };
  const auto make = [&](int port) {  // a port and its lock file, which nobody holds: dead
    std::ofstream(file(port, "")) << "x";
    std::ofstream(file(port, "_el")) << "";
  };
  EXPECT_EQ(UnusedParticipantId(3, 0, dir), -1);
  std::ofstream(file(UserUnicastPort(3, 0), "")) << "x";  // a sender's: nobody listened there
  make(MetatrafficUnicastPort(3, 0));                     // a living participant 0
  const int held = open(file(MetatrafficUnicastPort(3, 0), "_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(flock(held, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(UnusedParticipantId(3, 0, dir), -1);  // nothing dead: Fast DDS chooses
  make(UserUnicastPort(3, 1));                    // the user port a killed participant 1 left
  make(MetatrafficUnicastPort(4, 2));             // another domain's
  EXPECT_EQ(UnusedParticipantId(3, 0, dir), 2);
  EXPECT_EQ(UnusedParticipantId(3, 5, dir), 5);
  EXPECT_EQ(UnusedParticipantId(4, 0, dir), 0);
  EXPECT_EQ(UnusedParticipantId(4, 2, dir), 3);
  for (int k = 0; k < kParticipantsPerDomain; ++k) make(MetatrafficUnicastPort(5, k));
  EXPECT_EQ(UnusedParticipantId(5, 0, dir), -1);  // no id left: Fast DDS chooses then
  close(held);
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace clrvis::dds
