// What the DDS Security tests between real participants share (tests/secure_dds_test.cc,
// tests/forged_permissions_test.cc): a keystore with a recorder, a replayer and a second actor
// identity (actor-host3), another keystore of other CAs with the same roles, participants of
// them on one domain and partition over loopback, and whether a sample written by one reaches
// another.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>

#include "core/dds/endpoint.h"
#include "core/files.h"
#include "deploy/security/keystore.h"
#include "tests/support/processes.h"

namespace clrvis {

class SecureDdsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/clrvis-secure-dds-XXXXXX";
    root_ = ::mkdtemp(pattern);
    cli::KeystoreOptions keys, other;
    keys.dir = root_ + "/keys";
    other.dir = root_ + "/other";
    ASSERT_TRUE(cli::InitKeystore(keys).ok());
    ASSERT_TRUE(cli::AddIdentity({root_ + "/keys", "", "recorder", "recorder"}).ok());
    ASSERT_TRUE(cli::AddIdentity({root_ + "/keys", "", "actor-host3", "actor"}).ok());
    ASSERT_TRUE(cli::AddIdentity({root_ + "/keys", "", "replayer", "replayer"}).ok());
    ASSERT_TRUE(cli::InitKeystore(other).ok());  // other CAs, same roles
  }
  static void TearDownTestSuite() { std::system(("rm -rf " + root_).c_str()); }

  // A participant of this test's domain and partition as `identity` of `keystore` (none:
  // without security).
  StatusOr<std::unique_ptr<dds::Participant>> Make(const std::string& identity,
                                                   const std::string& keystore,
                                                   const std::string& partition = "",
                                                   const std::string& permissions = "") {
    dds::ParticipantOptions o;
    o.domain_id = domain_;
    o.partition = partition.empty() ? testing::UniquePartition() : partition;
    o.permissions = permissions;
    o.name = identity.empty() ? "stranger" : identity;
    o.loopback_only = true;
    o.keystore = keystore;
    o.identity = identity;
    return dds::Participant::Create(o);
  }
  std::unique_ptr<dds::Participant> MakeOk(const std::string& identity, const std::string& keystore,
                                           const std::string& partition = "",
                                           const std::string& permissions = "") {
    auto p = Make(identity, keystore, partition, permissions);
    EXPECT_TRUE(p.ok()) << p.status().ToString();
    return p.ok() ? std::move(p).value() : nullptr;
  }
  // `identity`'s permissions for `partition` only (cli::GrantPartition), in a file of their own
  // ("" and a failure if they cannot be made)
  std::string GrantedFile(const std::string& identity, const std::string& partition) const {
    auto granted = cli::GrantPartition({Keys(), "", identity, partition});
    const std::string file = root_ + "/" + identity + "-" + partition + ".p7s";
    if (!granted.ok() || !ReplaceFile(file, *granted, 0600).ok()) {
      ADD_FAILURE() << "no permissions of " << identity << " for " << partition << ": "
                    << granted.status().ToString();
      return "";
    }
    return file;
  }
  std::string Keys() const { return root_ + "/keys"; }
  std::string Other() const { return root_ + "/other"; }

  inline static std::string root_;
  const int domain_ = testing::UniqueDomainId();
};

// Whether `sample`, written by a new writer of `from`, reaches a new reader of `to` (both
// matched within 30 s, the sample taken within 30 s) unchanged.
template <typename T>
::testing::AssertionResult Delivered(dds::Participant* from, dds::Participant* to,
                                     const T& sample) {
  using namespace std::chrono_literals;
  auto writer = dds::Writer<T>::Create(from);
  auto reader = dds::Reader<T>::Create(to);
  if (!writer.ok() || !reader.ok()) {
    return ::testing::AssertionFailure()
           << "no endpoints: " << writer.status().ToString() << " " << reader.status().ToString();
  }
  if (!(*writer)->WaitForReaders(1, 30s).ok()) {
    return ::testing::AssertionFailure() << "the writer matched no reader";
  }
  if (!(*writer)->Write(sample).ok()) return ::testing::AssertionFailure() << "not written";
  T got;
  if (!(*reader)->TakeWithin(30s, &got).ok()) return ::testing::AssertionFailure() << "not taken";
  if (!(got == sample)) return ::testing::AssertionFailure() << "taken changed";
  return ::testing::AssertionSuccess();
}

// A copy of the keystore `keys` beside it, named `name` (replacing an earlier one).
inline std::string CopyOfKeystore(const std::string& keys, const std::string& name) {
  const std::string dir = ParentFolder(keys) + "/" + name;
  std::system(("rm -rf " + dir + " && cp -a " + keys + " " + dir).c_str());
  return dir;
}

}  // namespace clrvis
