// A run config and a command line's overrides made into participant options, and the refusal
// of a run across hosts without DDS Security: plain values, no participant.
#include "core/dds/participant_options.h"

#include <gtest/gtest.h>

namespace clrvis::dds {
namespace {

TEST(ParticipantOptionsTest, TheConfigGivesWhatTheCommandLineLeavesAlone) {
  DdsConfig config;
  config.domain_id = 7;
  config.peers = {"10.0.0.5"};
  config.discovery_server = "10.0.0.9:11811";
  config.discovery_deadline_s = 12;
  SecurityConfig security;
  security.keystore = "/keys";
  const ParticipantOptions o = ParticipantOptionsFor(config, security, {}, "actor-3", "actor");
  EXPECT_EQ(o.domain_id, 7);
  EXPECT_EQ(o.peers, config.peers);
  EXPECT_EQ(o.discovery_server, "10.0.0.9:11811");
  EXPECT_EQ(o.keystore, "/keys");
  EXPECT_EQ(o.name, "actor-3");
  EXPECT_EQ(o.role, "actor");
  EXPECT_EQ(o.identity, "actor") << "without an override, the role's own identity";
  EXPECT_EQ(o.discovery_deadline_s, 12);
  EXPECT_TRUE(o.partition.empty());
}

TEST(ParticipantOptionsTest, TheCommandLineWins) {
  DdsConfig config;
  config.domain_id = 7;
  config.peers = {"10.0.0.5"};
  DdsOverrides overrides;
  overrides.domain_id = 0;  // 0 is a domain, not "keep"
  overrides.partition = "run-1";
  overrides.peers = {"10.0.0.6", "10.0.0.7"};
  overrides.discovery_server = "10.0.0.8:11811";
  overrides.keystore = "/other-keys";
  overrides.identity = "actor-host3";
  overrides.permissions = "/run/actor.p7s";
  overrides.run_id = "0123456789abcd";
  overrides.loopback_only = true;
  const ParticipantOptions o = ParticipantOptionsFor(config, {}, overrides, "learner");
  EXPECT_EQ(o.domain_id, 0);
  EXPECT_EQ(o.partition, "run-1");
  EXPECT_EQ(o.peers, overrides.peers);
  EXPECT_EQ(o.discovery_server, "10.0.0.8:11811");
  EXPECT_EQ(o.keystore, "/other-keys");
  EXPECT_EQ(o.role, "learner") << "no role given: the name";
  EXPECT_EQ(o.identity, "actor-host3");
  EXPECT_EQ(o.permissions, "/run/actor.p7s");
  EXPECT_EQ(o.run_id, "0123456789abcd");
  EXPECT_TRUE(o.loopback_only);
}

TEST(ParticipantOptionsTest, AcrossHostsWithoutAKeystoreIsRefusedUnlessSaidInsecure) {
  ParticipantOptions one_host;
  EXPECT_TRUE(CheckSecureAcrossHosts(one_host, false).ok());
  ParticipantOptions peers;
  peers.peers = {"10.0.0.5"};
  ParticipantOptions server;
  server.discovery_server = "10.0.0.9:11811";
  for (const ParticipantOptions& across : {peers, server}) {
    const Status refused = CheckSecureAcrossHosts(across, false);
    EXPECT_FALSE(refused.ok());
    EXPECT_NE(refused.message().find("--keystore"), std::string::npos) << refused.message();
    EXPECT_NE(refused.message().find("--insecure"), std::string::npos) << refused.message();
    EXPECT_TRUE(CheckSecureAcrossHosts(across, true).ok());
    ParticipantOptions secured = across;
    secured.keystore = "/keys";
    EXPECT_TRUE(CheckSecureAcrossHosts(secured, false).ok());
  }
}

}  // namespace
}  // namespace clrvis::dds
