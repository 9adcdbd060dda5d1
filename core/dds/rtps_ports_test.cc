#include "core/dds/rtps_ports.h"

#include <gtest/gtest.h>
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

// An id one of whose unicast ports has a listener's lock file — a living participant's or one a
// dead one left — is not taken; the lowest other one is. A port file a sender made (no lock
// file) does not keep its id.
TEST(RtpsPortsTest, AnIdWithAPortFileLeftIsNotTaken) {
  const std::string dir = ::testing::TempDir() + "/rtps_ports_" + std::to_string(getpid());
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0);
  const auto make = [&](int port) {
    std::ofstream(dir + "/fastrtps_port" + std::to_string(port)) << "x";
    std::ofstream(dir + "/fastrtps_port" + std::to_string(port) + "_el") << "";
  };
  EXPECT_EQ(UnusedParticipantId(3, 0, dir), 0);
  std::ofstream(dir + "/fastrtps_port" + std::to_string(UserUnicastPort(3, 0))) << "x";
  EXPECT_EQ(UnusedParticipantId(3, 0, dir), 0);  // a sender's: nobody listened there yet
  make(MetatrafficUnicastPort(3, 0));            // a living participant 0
  make(UserUnicastPort(3, 0));
  make(UserUnicastPort(3, 1));         // the user port a killed participant 1 left
  make(MetatrafficUnicastPort(4, 2));  // another domain's
  EXPECT_EQ(UnusedParticipantId(3, 0, dir), 2);
  EXPECT_EQ(UnusedParticipantId(3, 5, dir), 5);
  EXPECT_EQ(UnusedParticipantId(4, 0, dir), 0);
  EXPECT_EQ(UnusedParticipantId(4, 2, dir), 3);
  for (int k = 0; k < kParticipantsPerDomain; ++k) make(MetatrafficUnicastPort(5, k));
  EXPECT_EQ(UnusedParticipantId(5, 0, dir), -1);  // Fast DDS chooses then
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace clrvis::dds
