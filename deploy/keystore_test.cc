// `clrvis security init` / `export` without DDS: what the keystore holds, who may read it, that
// every certificate and document is the CA's, and the checks a participant makes before using it.
#include "deploy/keystore.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>

#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "core/files.h"
#include "deploy/run_config.h"

namespace clrvis::cli {
namespace {

class KeystoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/clrvis-keystore-XXXXXX";
    root_ = ::mkdtemp(pattern);
    dir_ = root_ + "/keys";
  }
  void TearDown() override { std::system(("rm -rf " + root_).c_str()); }

  static int Mode(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return -1;
    return st.st_mode & 0777;
  }

  std::string root_, dir_;
};

TEST_F(KeystoreTest, EveryRoleHasAnIdentityOfTheCaWithItsOwnPermissions) {
  auto ca = InitKeystore({dir_});
  ASSERT_TRUE(ca.ok()) << ca.status().ToString();
  EXPECT_NE(ca->find("CN=CLRVis CA"), std::string::npos) << *ca;
  const dds::KeystoreFiles top = dds::KeystoreFilesOf(dir_, "");
  EXPECT_EQ(Mode(dir_), 0700);
  EXPECT_EQ(Mode(top.ca_key), 0600);
  EXPECT_EQ(Mode(top.ca_cert), 0644);
  auto governance = VerifySignedDocument(top.governance, top.ca_cert);
  ASSERT_TRUE(governance.ok()) << governance.status().ToString();
  EXPECT_NE(governance->find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(governance->find("<data_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_NE(governance->find("<metadata_protection_kind>SIGN"), std::string::npos);
  EXPECT_NE(governance->find("<discovery_protection_kind>ENCRYPT"), std::string::npos);
  // each submessage protected, not the message (Fast DDS 2.9.1 aborts signing one of no readers)
  EXPECT_NE(governance->find("<rtps_protection_kind>NONE"), std::string::npos);

  for (const dds::RoleTopics& role : dds::Roles()) {
    SCOPED_TRACE(role.role);
    const dds::KeystoreFiles f = dds::KeystoreFilesOf(dir_, role.role);
    EXPECT_TRUE(dds::CheckKeystore(dir_, role.role).ok());
    EXPECT_EQ(Mode(f.identity_dir), 0700);
    EXPECT_EQ(Mode(f.key), 0600);
    EXPECT_TRUE(VerifyCertificate(f.cert, top.ca_cert).ok());
    auto subject = CertificateSubject(f.cert);
    ASSERT_TRUE(subject.ok());
    EXPECT_EQ(subject->rfind("CN=" + role.role + ",", 0), 0u) << *subject;
    auto permissions = VerifySignedDocument(f.permissions, top.ca_cert);
    ASSERT_TRUE(permissions.ok()) << permissions.status().ToString();
    EXPECT_NE(permissions->find("<subject_name>" + *subject + "</subject_name>"),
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
  // an actor may not publish what the learner, the embedder or the labeler say
  std::string actor =
      *VerifySignedDocument(dds::KeystoreFilesOf(dir_, "actor").permissions, top.ca_cert);
  actor = actor.substr(0, actor.find("<subscribe>"));  // what it may publish
  for (const char* topic : {"clrvis/PolicyWeights", "clrvis/SampleRequest", "clrvis/StateMap",
                            "clrvis/ClusterRanking", "clrvis/Comparisons"}) {
    EXPECT_EQ(actor.find(std::string("<topic>") + topic), std::string::npos) << topic;
  }
}

TEST_F(KeystoreTest, NothingIsOverwrittenAndAnotherKeystoreHasAnotherCa) {
  ASSERT_TRUE(InitKeystore({dir_}).ok());
  const std::string ca = ReadFileUpTo(dir_ + "/ca.cert.pem", 1 << 20).value();
  const Status again = InitKeystore({dir_}).status();
  EXPECT_EQ(again.code(), StatusCode::kAlreadyExists) << again.ToString();
  EXPECT_EQ(ReadFileUpTo(dir_ + "/ca.cert.pem", 1 << 20).value(), ca);
  ASSERT_TRUE(InitKeystore({root_ + "/other"}).ok());
  EXPECT_FALSE(
      VerifyCertificate(dir_ + "/identities/actor/cert.pem", root_ + "/other/ca.cert.pem").ok());
  EXPECT_FALSE(VerifySignedDocument(dir_ + "/governance.p7s", root_ + "/other/ca.cert.pem").ok());
  EXPECT_FALSE(InitKeystore({root_ + "/short", 0}).ok());
}

TEST_F(KeystoreTest, AnExportHoldsTheNamedIdentitiesAndNeverTheCaKey) {
  ASSERT_TRUE(InitKeystore({dir_}).ok());
  const std::string out = root_ + "/for-actor-hosts";
  ASSERT_TRUE(ExportKeystore(dir_, {"actor"}, out).ok());
  EXPECT_TRUE(dds::CheckKeystore(out, "actor").ok());
  EXPECT_FALSE(PathExists(out + "/ca.key.pem"));
  EXPECT_FALSE(PathExists(out + "/identities/learner"));
  EXPECT_EQ(Mode(out), 0700);
  EXPECT_EQ(Mode(out + "/identities/actor/key.pem"), 0600);
  EXPECT_EQ(ReadFileUpTo(out + "/identities/actor/key.pem", 1 << 20).value(),
            ReadFileUpTo(dir_ + "/identities/actor/key.pem", 1 << 20).value());
  EXPECT_EQ(ExportKeystore(dir_, {"actor"}, out).code(), StatusCode::kAlreadyExists);
  EXPECT_FALSE(ExportKeystore(dir_, {"nosuch"}, root_ + "/x").ok());
}

TEST_F(KeystoreTest, AParticipantRefusesAnIncompleteOrOpenKeystore) {
  ASSERT_TRUE(InitKeystore({dir_}).ok());
  Status s = dds::CheckKeystore(dir_, "nosuch");
  EXPECT_NE(s.message().find("one of learner"), std::string::npos) << s.ToString();
  s = dds::CheckKeystore(root_ + "/missing", "actor");
  EXPECT_NE(s.message().find("clrvis security init"), std::string::npos) << s.ToString();
  const std::string key = dir_ + "/identities/actor/key.pem";
  ASSERT_EQ(::chmod(key.c_str(), 0644), 0);
  s = dds::CheckKeystore(dir_, "actor");
  EXPECT_NE(s.message().find("chmod 600"), std::string::npos) << s.ToString();
  ASSERT_EQ(::chmod(key.c_str(), 0600), 0);
  ::unlink((dir_ + "/identities/actor/permissions.p7s").c_str());
  s = dds::CheckKeystore(dir_, "actor");
  EXPECT_NE(s.message().find("permissions"), std::string::npos) << s.ToString();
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
