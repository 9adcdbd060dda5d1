// A node's endpoints come from the roles table (core/dds/role_endpoints.h): each role can make
// exactly the table's readers and writers, once each; one it is not given is refused with the
// role and topic named; AllMade() names what the node left unmade.
#include "core/dds/role_endpoints.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/support/processes.h"

namespace clrvis {
namespace {

std::unique_ptr<dds::Participant> MakeParticipant() {
  dds::ParticipantOptions options;
  options.partition = testing::UniquePartition();
  options.name = "role-endpoints-test";
  auto p = dds::Participant::Create(options);
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? std::move(p).value() : nullptr;
}

bool Has(const std::vector<std::string>& topics, const std::string& topic) {
  return std::find(topics.begin(), topics.end(), topic) != topics.end();
}

TEST(RoleEndpointsTest, EachRoleMakesExactlyTheTablesEndpoints) {
  auto participant = MakeParticipant();
  ASSERT_NE(participant, nullptr);
  for (const dds::RoleTopics& role : dds::Roles()) {
    SCOPED_TRACE(role.role);
    auto endpoints = dds::RoleEndpoints::Of(participant.get(), role.role);
    ASSERT_TRUE(endpoints.ok()) << endpoints.status().ToString();
    int made = 0;
    dds::ForEachMessageType([&](auto tag) {
      using T = typename decltype(tag)::type;
      const std::string topic = dds::TopicTraits<T>::kName;
      auto writer = endpoints->MakeWriter<T>();
      EXPECT_EQ(writer.ok(), Has(role.publish, topic)) << topic;
      if (!writer.ok()) {
        EXPECT_NE(writer.status().message().find("does not publish topic '" + topic + "'"),
                  std::string::npos)
            << writer.status().ToString();
      }
      auto reader = endpoints->MakeReader<T>();
      EXPECT_EQ(reader.ok(), Has(role.subscribe, topic)) << topic;
      made += writer.ok() + reader.ok();
    });
    EXPECT_EQ(made, static_cast<int>(role.publish.size() + role.subscribe.size()));
    EXPECT_TRUE(endpoints->AllMade().ok()) << endpoints->AllMade().ToString();
  }
}

TEST(RoleEndpointsTest, ASecondEndpointOfATopicIsRefused) {
  auto participant = MakeParticipant();
  ASSERT_NE(participant, nullptr);
  auto endpoints = dds::RoleEndpoints::Of(participant.get(), "actor");
  ASSERT_TRUE(endpoints.ok());
  auto first = endpoints->MakeWriter<msg::RolloutChunk>();
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  auto second = endpoints->MakeWriter<msg::RolloutChunk>();
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find("a second writer of topic"), std::string::npos)
      << second.status().ToString();
}

TEST(RoleEndpointsTest, AllMadeNamesWhatTheNodeLeftUnmade) {
  auto participant = MakeParticipant();
  ASSERT_NE(participant, nullptr);
  auto endpoints = dds::RoleEndpoints::Of(participant.get(), "embedder");
  ASSERT_TRUE(endpoints.ok());
  auto maps = endpoints->MakeWriter<msg::StateMap>();
  ASSERT_TRUE(maps.ok());
  const Status unmade = endpoints->AllMade();
  ASSERT_FALSE(unmade.ok());
  const std::string& m = unmade.message();
  EXPECT_NE(m.find("gives the embedder endpoints it never made"), std::string::npos) << m;
  EXPECT_NE(m.find(std::string(dds::TopicTraits<msg::LabelFrame>::kName) + " reader"),
            std::string::npos)
      << m;
  EXPECT_EQ(m.find(std::string(dds::TopicTraits<msg::StateMap>::kName) + " writer"),
            std::string::npos)
      << m;
}

TEST(RoleEndpointsTest, AnUnknownRoleIsRefused) {
  auto participant = MakeParticipant();
  ASSERT_NE(participant, nullptr);
  auto endpoints = dds::RoleEndpoints::Of(participant.get(), "oracle");
  ASSERT_FALSE(endpoints.ok());
  EXPECT_NE(endpoints.status().message().find("no role 'oracle'"), std::string::npos)
      << endpoints.status().ToString();
}

}  // namespace
}  // namespace clrvis
