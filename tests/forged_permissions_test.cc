// Documents an attacker makes, against real participants: a certificate with permissions not
// its own, or permissions changed after signing, is refused; permissions granting every topic,
// or a governance, signed by a node's own key (CVE-2023-24010's class: Debian's Fast DDS 2.9.1
// takes any signer that chains to the permissions CA) grant nothing to their holder and are
// refused by the run's nodes, since the permissions CA issues no certificate.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "deploy/security/pki.h"
#include "deploy/security/security_documents.h"
#include "tests/secure_dds_fixture.h"
#include "tests/support/samples.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

// A keystore folder whose "actor" identity is the actor's certificate and key with `permissions`
std::string ForgedKeystore(const std::string& keys, const std::string& name,
                           const std::string& permissions) {
  const std::string dir = CopyOfKeystore(keys, name);
  std::ofstream(dir + "/identities/actor/permissions.p7s") << permissions;
  return dir;
}

TEST_F(SecureDdsTest, PermissionsNotOfTheCertificateOrChangedAreRefused) {
  // the learner's permissions (signed by the CA) with the actor's certificate
  const std::string borrowed = ForgedKeystore(
      Keys(), "borrowed", testing::ReadFile(Keys() + "/identities/learner/permissions.p7s"));
  auto p = Make("actor", borrowed);
  EXPECT_FALSE(p.ok());
  // the actor's own permissions, granting one more topic after they were signed
  std::string text = testing::ReadFile(Keys() + "/identities/actor/permissions.p7s");
  const std::string grant = "<topic>clrvis/RolloutChunk</topic>";
  const size_t at = text.find(grant);
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "<topic>clrvis/PolicyWeights</topic>");
  const std::string changed = ForgedKeystore(Keys(), "changed", text);
  p = Make("actor", changed);
  EXPECT_FALSE(p.ok());
  // the untouched identity, as a control
  EXPECT_TRUE(Make("actor", Keys()).ok());
}

// What an attacker holding identity `signer`'s files makes of a copy of the keystore (Fast DDS
// 2.9.1 predates the fix of CVE-2023-24010, which took any signer that chains to the
// permissions CA): the actor's permissions granting every topic and a governance, both signed
// by `signer`'s own key, and the identity CA put where the permissions CA was, so that its own
// participant accepts them.
std::string AttackersKeystore(const std::string& keys, const std::string& name,
                              const std::string& signer) {
  const std::string dir = CopyOfKeystore(keys, name);
  const dds::KeystoreFiles top = dds::KeystoreFilesOf(dir, "");
  const dds::KeystoreFiles actor = dds::KeystoreFilesOf(dir, "actor");
  const dds::KeystoreFiles by = dds::KeystoreFilesOf(dir, signer);
  const cli::pki::KeyAndCertificate key{testing::ReadFile(by.key), testing::ReadFile(by.cert)};
  const std::string subject = cli::pki::FactsOf(testing::ReadFile(actor.cert)).value().subject;
  const dds::RoleTopics everything{
      "actor", dds::FindRole("replayer")->publish, dds::FindRole("recorder")->subscribe, {}};
  const std::string permissions =
      cli::PermissionsXml(everything, subject, "2020-01-01T00:00:00", "2099-01-01T00:00:00", {"*"});
  std::ofstream(actor.permissions) << cli::pki::SignDocument(permissions, key).value();
  std::ofstream(top.governance) << cli::pki::SignDocument(cli::GovernanceXml(), key).value();
  std::ofstream(top.permissions_ca) << testing::ReadFile(top.identity_ca);
  return dir;
}

TEST_F(SecureDdsTest, PermissionsANodeSignedItselfGrantNothing) {
  for (const char* signer : {"actor", "learner"}) {
    SCOPED_TRACE(std::string("signed by the key of ") + signer);
    const std::string forged = AttackersKeystore(Keys(), std::string("forged-") + signer, signer);
    // the attacker's participant is made, and may publish rankings and maps (for itself)
    auto attacker = MakeOk("actor", forged);
    ASSERT_TRUE(attacker);
    auto rankings_out = dds::Writer<msg::ClusterRanking>::Create(attacker.get());
    auto maps_out = dds::Writer<msg::StateMap>::Create(attacker.get());
    ASSERT_TRUE(rankings_out.ok() && maps_out.ok()) << rankings_out.status().ToString();

    // the run's learner and labeler, and the labeler's own ranking writer as the control
    auto learner = MakeOk("learner", Keys());
    auto labeler = MakeOk("labeler", Keys());
    ASSERT_TRUE(learner && labeler);
    auto rankings_in = std::move(dds::Reader<msg::ClusterRanking>::Create(learner.get())).value();
    auto maps_in = std::move(dds::Reader<msg::StateMap>::Create(labeler.get())).value();
    auto real_rankings = std::move(dds::Writer<msg::ClusterRanking>::Create(labeler.get())).value();
    ASSERT_TRUE(real_rankings->WaitForReaders(1, 30s).ok());
    std::this_thread::sleep_for(3s);  // as long again for the attacker's to match, if they could
    EXPECT_EQ((*rankings_out)->Matched(), 0);
    EXPECT_EQ((*maps_out)->Matched(), 0);
    EXPECT_EQ(rankings_in->Matched(), 1);
    for (int i = 0; i < 5; ++i) {
      ASSERT_TRUE((*rankings_out)->Write(testing::SampleClusterRanking(1000 + i)).ok());
      ASSERT_TRUE((*maps_out)->Write(testing::SampleStateMap(1000 + i)).ok());
    }
    ASSERT_TRUE(real_rankings->Write(testing::SampleClusterRanking(7)).ok());
    msg::ClusterRanking ranking;
    ASSERT_TRUE(rankings_in->TakeWithin(30s, &ranking).ok());
    EXPECT_EQ(ranking.round(), 7u);
    std::this_thread::sleep_for(1s);
    EXPECT_FALSE(rankings_in->TakeNext(&ranking)) << "a ranking of round " << ranking.round();
    msg::StateMap map;
    EXPECT_FALSE(maps_in->TakeNext(&map)) << "a map of round " << map.round();
  }
}

TEST_F(SecureDdsTest, AGovernanceOrPermissionsSignedByANodeAreRefusedByTheRunsOwn) {
  // the attacker's documents put into a legitimate node's keystore (the CAs left as they are)
  const std::string forged = AttackersKeystore(Keys(), "planted", "actor");
  const std::string planted = CopyOfKeystore(Keys(), "planted-governance");
  std::ofstream(planted + "/governance.p7s") << testing::ReadFile(forged + "/governance.p7s");
  EXPECT_FALSE(Make("learner", planted).ok());
  const std::string permissions = CopyOfKeystore(Keys(), "planted-permissions");
  std::ofstream(permissions + "/identities/actor/permissions.p7s")
      << testing::ReadFile(forged + "/identities/actor/permissions.p7s");
  EXPECT_FALSE(Make("actor", permissions).ok());
  EXPECT_TRUE(Make("actor", Keys()).ok());  // the control
}

}  // namespace
}  // namespace clrvis
