// `clrvis security init|add|revoke|renew|export` without DDS: what the keystore and its CA
// folder hold, who may read them, which CA signs what, and the checks a participant makes
// before using a keystore.
#include "deploy/security/keystore.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <ctime>
#include <fstream>

#include "core/dds/identity_roster.h"
#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "core/files.h"
#include "deploy/run/run_config.h"
#include "deploy/security/pki.h"

namespace clrvis::cli {
namespace {

std::string Text(const std::string& path) { return ReadFileUpTo(path, 1 << 20).value(); }

class KeystoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/clrvis-keystore-XXXXXX";
    root_ = ::mkdtemp(pattern);
    dir_ = root_ + "/keys";
    ca_dir_ = root_ + "/keys.ca";
  }
  void TearDown() override { std::system(("rm -rf " + root_).c_str()); }

  static int Mode(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return -1;
    return st.st_mode & 0777;
  }
  dds::KeystoreFiles Top() const { return dds::KeystoreFilesOf(dir_, ""); }

  std::string root_, dir_, ca_dir_;
};

TEST_F(KeystoreTest, EveryNodeRoleHasAnIdentityOfOneCaAndPermissionsOfTheOther) {
  auto subject = InitKeystore(KeystoreAt(dir_));
  ASSERT_TRUE(subject.ok()) << subject.status().ToString();
  EXPECT_NE(subject->find("CN=CLRVis identity CA"), std::string::npos) << *subject;
  const dds::KeystoreFiles top = Top();
  const CaFiles ca = CaFilesOf(ca_dir_);
  EXPECT_EQ(Mode(dir_), 0700);
  EXPECT_EQ(Mode(ca_dir_), 0700);
  EXPECT_EQ(Mode(ca.identity_key), 0600);
  EXPECT_EQ(Mode(ca.permissions_key), 0600);
  EXPECT_EQ(Text(top.identity_ca), Text(ca.identity_cert));
  EXPECT_EQ(Text(top.permissions_ca), Text(ca.permissions_cert));
  EXPECT_NE(Text(top.identity_ca), Text(top.permissions_ca));
  EXPECT_TRUE(pki::RevokedSerials(Text(top.crl)).value().empty());
  // the governance is the permissions CA's, and only its
  auto governance = pki::VerifySignedDocument(Text(top.governance), Text(top.permissions_ca));
  ASSERT_TRUE(governance.ok()) << governance.status().ToString();
  EXPECT_FALSE(pki::VerifySignedDocument(Text(top.governance), Text(top.identity_ca)).ok());
  EXPECT_NE(governance->find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(governance->find("<data_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_NE(governance->find("<metadata_protection_kind>SIGN"), std::string::npos);
  EXPECT_NE(governance->find("<discovery_protection_kind>ENCRYPT"), std::string::npos);
  // each submessage protected, not the message (Fast DDS 2.9.1 aborts signing one of no readers)
  EXPECT_NE(governance->find("<rtps_protection_kind>NONE"), std::string::npos);

  for (const std::string& name : DefaultIdentities()) {
    SCOPED_TRACE(name);
    const dds::RoleTopics& role = *dds::FindRole(name);
    const dds::KeystoreFiles f = dds::KeystoreFilesOf(dir_, name);
    EXPECT_TRUE(dds::CheckKeystore(dir_, name).ok()) << dds::CheckKeystore(dir_, name).ToString();
    EXPECT_EQ(dds::RoleOfIdentity(dir_, name).value(), name);
    EXPECT_EQ(Mode(f.identity_dir), 0700);
    EXPECT_EQ(Mode(f.key), 0600);
    EXPECT_TRUE(dds::VerifyIssuedBy(Text(f.cert), Text(top.identity_ca), Text(top.crl)).ok());
    EXPECT_FALSE(dds::VerifyIssuedBy(Text(f.cert), Text(top.permissions_ca)).ok());
    const pki::CertificateFacts facts = pki::FactsOf(Text(f.cert)).value();
    EXPECT_EQ(facts.subject.rfind("CN=" + name + ",OU=" + name + ",O=CLRVis keystore ", 0), 0u)
        << facts.subject;
    // months, not years
    const double days = (facts.not_after - std::time(nullptr)) / 86400.0;
    EXPECT_GT(days, 179);
    EXPECT_LT(days, 181);
    auto permissions = pki::VerifySignedDocument(Text(f.permissions), Text(top.permissions_ca));
    ASSERT_TRUE(permissions.ok()) << permissions.status().ToString();
    EXPECT_FALSE(pki::VerifySignedDocument(Text(f.permissions), Text(top.identity_ca)).ok());
    EXPECT_NE(permissions->find("<subject_name>" + facts.subject + "</subject_name>"),
              std::string::npos);
    // exactly the role's topics: each one granted, in its own section
    const size_t publish = permissions->find("<publish>");
    const size_t subscribe = permissions->find("<subscribe>");
    for (const std::string& t : role.publish) {
      const size_t at = permissions->find("<topic>" + t + "</topic>", publish);
      EXPECT_TRUE(at != std::string::npos && (subscribe == std::string::npos || at < subscribe))
          << t;
    }
    size_t granted = 0;
    for (size_t at = permissions->find("<topic>"); at != std::string::npos;
         at = permissions->find("<topic>", at + 1)) {
      ++granted;
    }
    EXPECT_EQ(granted, role.publish.size() + role.subscribe.size());
    EXPECT_NE(permissions->find("<default>DENY</default>"), std::string::npos);
  }
  // a recorder or a replayer only on request
  EXPECT_FALSE(PathExists(dir_ + "/identities/recorder"));
  EXPECT_FALSE(PathExists(dir_ + "/identities/replayer"));
  // an actor may not publish what the learner, the embedder or the labeler say
  std::string actor =
      pki::VerifySignedDocument(Text(dds::KeystoreFilesOf(dir_, "actor").permissions),
                                Text(top.permissions_ca))
          .value();
  actor = actor.substr(0, actor.find("<subscribe>"));  // what it may publish
  for (const char* topic : {"clrvis/PolicyWeights", "clrvis/SampleRequest", "clrvis/StateMap",
                            "clrvis/ClusterRanking", "clrvis/Comparisons"}) {
    EXPECT_EQ(actor.find(std::string("<topic>") + topic), std::string::npos) << topic;
  }
}

TEST_F(KeystoreTest, ADocumentSignedByANodesOwnKeyDoesNotVerify) {
  ASSERT_TRUE(InitKeystore(KeystoreAt(dir_)).ok());
  // CVE-2023-24010's class: the actor signs itself permissions with its own key; its
  // certificate chains to the identity CA, never to the permissions CA it is checked against
  const dds::KeystoreFiles actor = dds::KeystoreFilesOf(dir_, "actor");
  const std::string forged =
      pki::SignDocument("<dds>everything</dds>", {Text(actor.key), Text(actor.cert)}).value();
  EXPECT_TRUE(pki::VerifySignedDocument(forged, Text(actor.cert)).ok());  // it is its signature
  EXPECT_FALSE(pki::VerifySignedDocument(forged, Text(Top().permissions_ca)).ok());
  EXPECT_FALSE(pki::VerifySignedDocument(forged, Text(Top().identity_ca)).ok());
}

TEST_F(KeystoreTest, NothingIsOverwrittenAndAnotherKeystoreHasOtherCas) {
  ASSERT_TRUE(InitKeystore(KeystoreAt(dir_)).ok());
  const std::string ca = Text(Top().identity_ca);
  const Status again = InitKeystore(KeystoreAt(dir_)).status();
  EXPECT_EQ(again.code(), StatusCode::kAlreadyExists) << again.ToString();
  EXPECT_EQ(Text(Top().identity_ca), ca);
  // the CA folder inside the keystore is refused
  EXPECT_EQ(InitKeystore({root_ + "/inside", root_ + "/inside/ca"}).status().code(),
            StatusCode::kInvalidArgument);
  ASSERT_TRUE(InitKeystore(KeystoreAt(root_ + "/other")).ok());
  const dds::KeystoreFiles other = dds::KeystoreFilesOf(root_ + "/other", "");
  EXPECT_FALSE(
      dds::VerifyIssuedBy(Text(dir_ + "/identities/actor/cert.pem"), Text(other.identity_ca)).ok());
  EXPECT_FALSE(pki::VerifySignedDocument(Text(Top().governance), Text(other.permissions_ca)).ok());
  EXPECT_FALSE(InitKeystore({root_ + "/short", "", 0}).ok());
  // another keystore's CA folder adds nothing to this one
  const Status wrong_ca = AddIdentity({dir_, root_ + "/other.ca", "actor-x", "actor"}).status();
  EXPECT_EQ(wrong_ca.code(), StatusCode::kFailedPrecondition) << wrong_ca.ToString();
  EXPECT_FALSE(PathExists(dir_ + "/identities/actor-x"));
}

TEST_F(KeystoreTest, AnIdentityIsAddedRevokedAndRenewed) {
  ASSERT_TRUE(InitKeystore(KeystoreAt(dir_)).ok());
  auto subject = AddIdentity({dir_, "", "actor-host3", "actor", 30});
  ASSERT_TRUE(subject.ok()) << subject.status().ToString();
  EXPECT_EQ(subject->rfind("CN=actor-host3,OU=actor,", 0), 0u) << *subject;
  EXPECT_TRUE(dds::CheckKeystore(dir_, "actor-host3").ok());
  EXPECT_EQ(dds::RoleOfIdentity(dir_, "actor-host3").value(), "actor");
  const dds::KeystoreFiles host3 = dds::KeystoreFilesOf(dir_, "actor-host3");
  const std::string cert = Text(host3.cert);
  EXPECT_LT(pki::FactsOf(cert).value().not_after, std::time(nullptr) + 31 * 86400);
  // refused: the same name again, a role that is none, a name that is none
  EXPECT_EQ(AddIdentity({dir_, "", "actor-host3", "actor"}).status().code(),
            StatusCode::kAlreadyExists);
  EXPECT_EQ(AddIdentity({dir_, "", "x", "boss"}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(AddIdentity({dir_, "", "../x", "actor"}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(AddIdentity({dir_, "", "Host", "actor"}).status().code(), StatusCode::kInvalidArgument);
  // a recorder on request
  ASSERT_TRUE(AddIdentity({dir_, "", "recorder", "recorder"}).ok());
  EXPECT_EQ(dds::RoleOfIdentity(dir_, "recorder").value(), "recorder");

  // revoked: in the CRL, no longer valid against it, gone from identities/
  ASSERT_TRUE(RevokeIdentity(IdentityIn(dir_, "actor-host3")).ok());
  const std::string serial = pki::FactsOf(cert).value().serial_hex;
  const std::vector<std::string> revoked = pki::RevokedSerials(Text(Top().crl)).value();
  ASSERT_EQ(revoked.size(), 1u);
  EXPECT_EQ(revoked[0], serial);
  EXPECT_EQ(Text(Top().crl), Text(CaFilesOf(ca_dir_).crl));
  EXPECT_FALSE(dds::VerifyIssuedBy(cert, Text(Top().identity_ca), Text(Top().crl)).ok());
  EXPECT_FALSE(PathExists(host3.identity_dir));
  EXPECT_TRUE(PathExists(dir_ + "/revoked/actor-host3." + serial + "/cert.pem"));
  EXPECT_EQ(dds::CheckKeystore(dir_, "actor-host3").code(), StatusCode::kNotFound);
  EXPECT_EQ(RevokeIdentity(IdentityIn(dir_, "actor-host3")).code(), StatusCode::kNotFound);

  // renewed: a new key and certificate of the same role, the old one revoked
  const dds::KeystoreFiles learner = dds::KeystoreFilesOf(dir_, "learner");
  const std::string old_cert = Text(learner.cert), old_key = Text(learner.key);
  auto renewed = RenewIdentity({dir_, "", "learner", "", 90});
  ASSERT_TRUE(renewed.ok()) << renewed.status().ToString();
  EXPECT_NE(Text(learner.cert), old_cert);
  EXPECT_NE(Text(learner.key), old_key);
  EXPECT_EQ(dds::RoleOfIdentity(dir_, "learner").value(), "learner");
  EXPECT_TRUE(dds::CheckKeystore(dir_, "learner").ok());
  EXPECT_TRUE(
      dds::VerifyIssuedBy(Text(learner.cert), Text(Top().identity_ca), Text(Top().crl)).ok());
  EXPECT_FALSE(dds::VerifyIssuedBy(old_cert, Text(Top().identity_ca), Text(Top().crl)).ok());
  EXPECT_EQ(pki::RevokedSerials(Text(Top().crl)).value().size(), 2u);
}

TEST_F(KeystoreTest, TheRosterNamesEveryValidIdentityByItsGuidPrefix) {
  ASSERT_TRUE(InitKeystore(KeystoreAt(dir_)).ok());
  ASSERT_TRUE(AddIdentity({dir_, "", "actor-host3", "actor"}).ok());
  dds::IdentityRoster roster(dir_);
  EXPECT_EQ(roster.size(), DefaultIdentities().size() + 1);
  dds::GuidPrefix prefix{};
  const auto start = dds::PrefixStartOf(Text(dir_ + "/identities/actor-host3/cert.pem")).value();
  std::copy(start.begin(), start.end(), prefix.begin());
  dds::KnownIdentity who;
  ASSERT_TRUE(roster.Find(prefix, &who));
  EXPECT_EQ(who.name, "actor-host3");
  EXPECT_EQ(who.role, "actor");
  prefix[0] ^= 0x01;
  EXPECT_FALSE(roster.Find(prefix, &who));
  // one added later is found, one revoked is not
  ASSERT_TRUE(AddIdentity({dir_, "", "actor-host4", "actor"}).ok());
  const auto start4 = dds::PrefixStartOf(Text(dir_ + "/identities/actor-host4/cert.pem")).value();
  std::copy(start4.begin(), start4.end(), prefix.begin());
  EXPECT_TRUE(roster.Find(prefix, &who));
  EXPECT_EQ(who.name, "actor-host4");
  ASSERT_TRUE(RevokeIdentity(IdentityIn(dir_, "actor-host3")).ok());
  dds::IdentityRoster after(dir_);
  std::copy(start.begin(), start.end(), prefix.begin());
  EXPECT_FALSE(after.Find(prefix, &who));
}

TEST_F(KeystoreTest, AnExportHoldsEveryCertificateTheNamedKeysAndNeverACaKey) {
  ASSERT_TRUE(InitKeystore(KeystoreAt(dir_)).ok());
  ASSERT_TRUE(AddIdentity({dir_, "", "actor-host3", "actor"}).ok());
  const std::string out = root_ + "/for-host3";
  ASSERT_TRUE(ExportKeystore(dir_, {"actor-host3"}, out).ok());
  EXPECT_TRUE(dds::CheckKeystore(out, "actor-host3").ok());
  EXPECT_EQ(Mode(out), 0700);
  EXPECT_EQ(Mode(out + "/identities/actor-host3/key.pem"), 0600);
  EXPECT_EQ(Text(out + "/identities/actor-host3/key.pem"),
            Text(dir_ + "/identities/actor-host3/key.pem"));
  // who the peers are, but not their keys
  EXPECT_EQ(Text(out + "/identities/learner/cert.pem"),
            Text(dir_ + "/identities/learner/cert.pem"));
  EXPECT_FALSE(PathExists(out + "/identities/learner/key.pem"));
  EXPECT_FALSE(PathExists(out + "/identities/actor/key.pem"));
  EXPECT_EQ(dds::CheckKeystore(out, "learner").code(), StatusCode::kNotFound);
  for (const char* f : {"identity_ca.key.pem", "permissions_ca.key.pem"}) {
    EXPECT_FALSE(PathExists(out + "/" + f));
  }
  EXPECT_EQ(ExportKeystore(dir_, {"actor-host3"}, out).code(), StatusCode::kAlreadyExists);
  EXPECT_FALSE(ExportKeystore(dir_, {"nosuch"}, root_ + "/x").ok());
}

TEST_F(KeystoreTest, AParticipantRefusesAnIncompleteOrOpenKeystoreOrOneWithAKey) {
  ASSERT_TRUE(InitKeystore(KeystoreAt(dir_)).ok());
  Status s = dds::CheckKeystore(dir_, "No Such");
  EXPECT_NE(s.message().find("not an identity's name"), std::string::npos) << s.ToString();
  s = dds::CheckKeystore(root_ + "/missing", "actor");
  EXPECT_NE(s.message().find("clrvis security init"), std::string::npos) << s.ToString();
  const std::string key = dir_ + "/identities/actor/key.pem";
  ASSERT_EQ(::chmod(key.c_str(), 0644), 0);
  s = dds::CheckKeystore(dir_, "actor");
  EXPECT_NE(s.message().find("chmod 600"), std::string::npos) << s.ToString();
  ASSERT_EQ(::chmod(key.c_str(), 0600), 0);
  // a CA's key copied into the keystore, under any name
  const std::string copied = dir_ + "/backup.pem";
  std::ofstream(copied) << Text(CaFilesOf(ca_dir_).permissions_key);
  s = dds::CheckKeystore(dir_, "actor");
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find(copied), std::string::npos) << s.ToString();
  ::unlink(copied.c_str());
  EXPECT_TRUE(dds::CheckKeystore(dir_, "actor").ok());
  ::unlink((dir_ + "/identities/actor/permissions.p7s").c_str());
  s = dds::CheckKeystore(dir_, "actor");
  EXPECT_NE(s.message().find("permissions"), std::string::npos) << s.ToString();
  // a keystore of the one-CA layout
  ASSERT_TRUE(MakeDirectories(root_ + "/old").ok());
  std::ofstream(root_ + "/old/ca.cert.pem") << Text(Top().identity_ca);
  s = dds::CheckKeystore(root_ + "/old", "actor");
  EXPECT_NE(s.message().find("CVE-2023-24010"), std::string::npos) << s.ToString();
}

TEST_F(KeystoreTest, AConfigsKeystoreIsRelativeToTheConfigsFolder) {
  const std::string yaml = root_ + "/conf/run.yaml";
  ASSERT_TRUE(MakeDirectories(root_ + "/conf").ok());
  std::ofstream(yaml) << "security: {keystore: ../keys}\n";
  auto config = LoadRunConfig(yaml);
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->security.keystore, root_ + "/conf/../keys");
  std::ofstream(yaml) << "security: {keystore: ../keys, key: x}\n";
  EXPECT_FALSE(LoadRunConfig(yaml).ok());
}

}  // namespace
}  // namespace clrvis::cli
