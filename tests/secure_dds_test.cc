// DDS Security between real participants (tests/secure_run_test.cc runs a whole secure run):
// the identities of one keystore talk, encrypted, with large samples fragmented; a participant
// without security, and one holding another CA's certificates, never match anything of theirs;
// a status is taken only as the role of its writer's certificate; a revoked identity is refused
// at its next join; the permissions of a role are enforced (an actor cannot publish
// PolicyWeights or ClusterRanking, nor subscribe to rankings), and permissions for one run's
// partition open no other. (Documents an attacker forged: tests/forged_permissions_test.cc.)
#include <gtest/gtest.h>

#include <chrono>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <thread>

#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "tests/secure_dds_fixture.h"
#include "tests/support/samples.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

msg::PolicyWeights BigWeights(uint64_t version) {
  return testing::SamplePolicyWeights(version, 600000);  // 2.4 MB: fragmented, encrypted
}

TEST_F(SecureDdsTest, TheIdentitiesOfOneKeystoreTalkWithLargeSamples) {
  auto learner = MakeOk("learner", Keys());
  auto actor = MakeOk("actor", Keys());
  ASSERT_TRUE(learner && actor);
  EXPECT_TRUE(Delivered(learner.get(), actor.get(), BigWeights(7)));
  // and the other way: an actor's frames reach the learner
  EXPECT_TRUE(Delivered(actor.get(), learner.get(), testing::SampleLabelFrame(42)));
}

TEST_F(SecureDdsTest, AStrangerAndAnotherCasLearnerNeverMatch) {
  auto learner = MakeOk("learner", Keys());
  auto actor = MakeOk("actor", Keys());
  auto stranger = MakeOk("", "");              // no security at all
  auto impostor = MakeOk("learner", Other());  // a learner's certificate of another CA
  ASSERT_TRUE(learner && actor && stranger && impostor);
  using dds::Reader;
  using dds::Writer;
  auto weights_out = std::move(Writer<msg::PolicyWeights>::Create(learner.get())).value();
  auto weights_in = std::move(Reader<msg::PolicyWeights>::Create(actor.get())).value();
  auto requests_in = std::move(Reader<msg::SampleRequest>::Create(actor.get())).value();
  auto statuses_in = std::move(Reader<msg::NodeStatus>::Create(actor.get())).value();
  // the stranger eavesdrops on the weights and sends a stop and a request from far ahead
  auto eavesdrop = std::move(Reader<msg::PolicyWeights>::Create(stranger.get())).value();
  auto stop_out = std::move(Writer<msg::NodeStatus>::Create(stranger.get())).value();
  auto request_out = std::move(Writer<msg::SampleRequest>::Create(stranger.get())).value();
  // the impostor sends weights of the last version there can be
  auto impostor_out = std::move(Writer<msg::PolicyWeights>::Create(impostor.get())).value();

  // the run's own pair matches; then the others have had as long, and more, to match
  ASSERT_TRUE(weights_out->WaitForReaders(1, 30s).ok());
  std::this_thread::sleep_for(3s);
  EXPECT_EQ(weights_out->Matched(), 1);
  EXPECT_EQ(weights_in->Matched(), 1);
  EXPECT_EQ(eavesdrop->Matched(), 0);
  EXPECT_EQ(stop_out->Matched(), 0);
  EXPECT_EQ(request_out->Matched(), 0);
  EXPECT_EQ(impostor_out->Matched(), 0);

  // the hostile samples go out anyway (to whoever might listen); only the learner's arrive
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(impostor_out->Write(BigWeights(~uint64_t{0})).ok());
    msg::NodeStatus stop = testing::SampleNodeStatus(1);
    stop.role("learner");
    stop.health(msg::HEALTH_STOPPING);
    ASSERT_TRUE(stop_out->Write(stop).ok());
    ASSERT_TRUE(request_out->Write(testing::SampleSampleRequest(1000000)).ok());
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(weights_out->Write(BigWeights(3)).ok());
  msg::PolicyWeights got;
  ASSERT_TRUE(weights_in->TakeWithin(30s, &got).ok());
  EXPECT_EQ(got.version(), 3u);
  std::this_thread::sleep_for(1s);
  EXPECT_FALSE(weights_in->TakeNext(&got)) << "a second sample, version " << got.version();
  msg::NodeStatus status;
  EXPECT_FALSE(statuses_in->TakeNext(&status)) << "a status from " << status.role();
  msg::SampleRequest request;
  EXPECT_FALSE(requests_in->TakeNext(&request)) << "a request of round " << request.round();
  EXPECT_FALSE(eavesdrop->TakeNext(&got));
}

TEST_F(SecureDdsTest, AStatusIsTakenOnlyAsTheRoleOfItsWritersCertificate) {
  // an identity of one role cannot be used as another's
  dds::ParticipantOptions as_learner;
  as_learner.domain_id = domain_;
  as_learner.loopback_only = true;
  as_learner.keystore = Keys();
  as_learner.identity = "actor-host3";
  as_learner.role = "learner";
  const auto refused = dds::Participant::Create(as_learner);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("is a actor's, not a learner's"), std::string::npos)
      << refused.status().ToString();

  auto watcher = MakeOk("actor", Keys());
  auto learner = MakeOk("learner", Keys());
  auto host3 = MakeOk("actor-host3", Keys());
  ASSERT_TRUE(watcher && learner && host3);
  auto statuses = std::move(dds::Reader<msg::NodeStatus>::Create(watcher.get())).value();
  auto from_learner = std::move(dds::Writer<msg::NodeStatus>::Create(learner.get())).value();
  auto from_host3 = std::move(dds::Writer<msg::NodeStatus>::Create(host3.get())).value();
  ASSERT_TRUE(from_learner->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE(from_host3->WaitForReaders(1, 30s).ok());
  // the actor's certificate says it is the learner, stopping the run (NodeStatus is best
  // effort: sent until one arrived and was refused); then each says its own role
  msg::NodeStatus forged = testing::SampleNodeStatus(1);
  forged.role("learner");
  forged.health(msg::HEALTH_STOPPING);
  msg::NodeStatus learners = testing::SampleNodeStatus(2);
  learners.role("learner");
  msg::NodeStatus host3s = testing::SampleNodeStatus(2);
  host3s.role("actor");
  host3s.node_id("actor-7");
  std::map<std::string, std::string> taken;  // role -> the certificate that wrote it
  const auto take = [&] {
    msg::NodeStatus s;
    eprosima::fastdds::dds::SampleInfo info;
    while (statuses->TakeNext(&s, &info)) {
      EXPECT_NE(s.health(), msg::HEALTH_STOPPING) << "the forged status was taken";
      taken[s.role()] = watcher->WriterOf(info).identity;
    }
  };
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (watcher->foreign_samples() == 0 && std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(from_host3->Write(forged).ok());
    std::this_thread::sleep_for(50ms);
    take();
  }
  EXPECT_GE(watcher->foreign_samples(), 1u);
  EXPECT_TRUE(taken.empty());
  while (taken.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(from_learner->Write(learners).ok());
    ASSERT_TRUE(from_host3->Write(host3s).ok());
    std::this_thread::sleep_for(50ms);
    take();
  }
  EXPECT_EQ(taken["learner"], "learner");
  EXPECT_EQ(taken["actor"], "actor-host3");
}

TEST_F(SecureDdsTest, ARevokedIdentityIsRefusedAtItsNextJoin) {
  // a host's identity, exported to it; then the host is lost and its identity revoked
  ASSERT_TRUE(cli::AddIdentity({Keys(), "", "actor-lost", "actor"}).ok());
  const std::string lost_host = root_ + "/lost-host";
  ASSERT_TRUE(cli::ExportKeystore(Keys(), {"actor-lost"}, lost_host).ok());
  ASSERT_TRUE(cli::RevokeIdentity(cli::IdentityIn(Keys(), "actor-lost")).ok());
  // with the keystore's new CRL its own participant is refused outright
  ASSERT_TRUE(cli::ExportKeystore(Keys(), {"actor"}, root_ + "/after").ok());
  std::system(
      ("cp -a " + lost_host + "/identities/actor-lost " + root_ + "/after/identities/actor-lost")
          .c_str());
  EXPECT_FALSE(Make("actor-lost", root_ + "/after").ok());

  // the lost host's own copy (the old CRL) still makes one: the run's nodes refuse it
  auto lost = MakeOk("actor-lost", lost_host);
  auto actor = MakeOk("actor", Keys());
  auto learner = MakeOk("learner", Keys());
  ASSERT_TRUE(lost && actor && learner);
  auto chunks_in = std::move(dds::Reader<msg::RolloutChunk>::Create(learner.get())).value();
  auto from_lost = std::move(dds::Writer<msg::RolloutChunk>::Create(lost.get())).value();
  auto from_actor = std::move(dds::Writer<msg::RolloutChunk>::Create(actor.get())).value();
  ASSERT_TRUE(from_actor->WaitForReaders(1, 30s).ok());  // the control matches
  std::this_thread::sleep_for(3s);  // as long again for the revoked one, if it could
  EXPECT_EQ(from_lost->Matched(), 0);
  EXPECT_EQ(chunks_in->Matched(), 1);
}

TEST_F(SecureDdsTest, AnActorsPermissionsAreEnforced) {
  auto actor = MakeOk("actor", Keys());
  ASSERT_TRUE(actor);
  // what an actor may do
  EXPECT_TRUE(dds::Writer<msg::RolloutChunk>::Create(actor.get()).ok());
  EXPECT_TRUE(dds::Writer<msg::LabelFrame>::Create(actor.get()).ok());
  EXPECT_TRUE(dds::Reader<msg::PolicyWeights>::Create(actor.get()).ok());
  // and what it may not: Fast DDS refuses the endpoints
  EXPECT_FALSE(dds::Writer<msg::PolicyWeights>::Create(actor.get()).ok());
  EXPECT_FALSE(dds::Writer<msg::ClusterRanking>::Create(actor.get()).ok());
  EXPECT_FALSE(dds::Writer<msg::Comparisons>::Create(actor.get()).ok());
  EXPECT_FALSE(dds::Writer<msg::SampleRequest>::Create(actor.get()).ok());
  EXPECT_FALSE(dds::Writer<msg::StateMap>::Create(actor.get()).ok());
  EXPECT_FALSE(dds::Reader<msg::ClusterRanking>::Create(actor.get()).ok());
  // the recorder reads everything and writes nothing
  auto recorder = MakeOk("recorder", Keys());
  ASSERT_TRUE(recorder);
  EXPECT_TRUE(dds::Reader<msg::ClusterRanking>::Create(recorder.get()).ok());
  EXPECT_FALSE(dds::Writer<msg::NodeStatus>::Create(recorder.get()).ok());
}

// Permissions for one run's partition (`clrvis run --permissions-ca`, `security grant`): the
// identity's topics there and in no other partition; a replayer publishes in capture
// partitions only, and a capture partition, a pattern, a replayer or another keystore's CA is
// never granted.
TEST_F(SecureDdsTest, PermissionsOfOneRunGrantItsPartitionOnly) {
  const std::string run = testing::UniquePartition() + "-run";
  const std::string file = GrantedFile("actor", run);
  ASSERT_FALSE(file.empty());

  // in the run's partition: an actor's frames reach the run's learner, and only its topics
  auto actor = MakeOk("actor", Keys(), run, file);
  auto learner = MakeOk("learner", Keys(), run);
  ASSERT_TRUE(actor && learner);
  const msg::LabelFrame frame = testing::SampleLabelFrame(7);
  EXPECT_TRUE(Delivered(actor.get(), learner.get(), frame));
  EXPECT_FALSE(dds::Writer<msg::PolicyWeights>::Create(actor.get()).ok());
  // in any other partition: nothing
  auto elsewhere = MakeOk("actor", Keys(), run + "-other", file);
  ASSERT_TRUE(elsewhere);
  EXPECT_FALSE(dds::Writer<msg::LabelFrame>::Create(elsewhere.get()).ok());
  EXPECT_FALSE(dds::Writer<msg::NodeStatus>::Create(elsewhere.get()).ok());
  EXPECT_FALSE(dds::Reader<msg::PolicyWeights>::Create(elsewhere.get()).ok());

  // a replayer: no writer in a run's partition; in a capture partition, to a recorder
  auto replayer_in_run = MakeOk("replayer", Keys(), run);
  ASSERT_TRUE(replayer_in_run);
  EXPECT_FALSE(dds::Writer<msg::PolicyWeights>::Create(replayer_in_run.get()).ok());
  EXPECT_FALSE(dds::Writer<msg::NodeStatus>::Create(replayer_in_run.get()).ok());
  const std::string capture = std::string(dds::kCapturePartitionPrefix) + run;
  auto replayer = MakeOk("replayer", Keys(), capture);
  auto recorder = MakeOk("recorder", Keys(), capture);
  ASSERT_TRUE(replayer && recorder);
  EXPECT_TRUE(Delivered(replayer.get(), recorder.get(), frame));

  // never granted
  for (const cli::PartitionGrant& bad :
       {cli::PartitionGrant{Keys(), "", "actor", capture},
        cli::PartitionGrant{Keys(), "", "actor", "*"},
        cli::PartitionGrant{Keys(), "", "actor", "run-?"},
        cli::PartitionGrant{Keys(), "", "replayer", run},
        cli::PartitionGrant{Keys(), "", "nobody", run},
        cli::PartitionGrant{Keys(), Other() + ".ca", "actor", run},
        cli::PartitionGrant{Keys(), "", "actor", dds::kNoRunPartition}}) {
    EXPECT_FALSE(cli::GrantPartition(bad).ok()) << bad.name << " " << bad.partition;
  }
}

// An identity with per-run grants only (`security add --per-run-only`): its standing
// permissions join no run — a stolen copy of its files is useless without a run's grant. A node
// of it refuses to start without one, saying how to get it; used anyway (as an attacker holding
// the files would), Fast DDS lets it make no endpoint in a run's partition; with the run's grant
// it works there as its role.
TEST_F(SecureDdsTest, AnIdentityWithPerRunGrantsOnlyJoinsOnlyTheRunsThatGrantIt) {
  cli::IdentityOptions add{Keys(), "", "actor-host7", "actor"};
  add.per_run_only = true;
  ASSERT_TRUE(cli::AddIdentity(add).ok());
  const std::string standing = dds::KeystoreFilesOf(Keys(), "actor-host7").permissions;
  EXPECT_TRUE(dds::GrantsPerRunOnly(standing).value());
  const std::string run = testing::UniquePartition() + "-run";

  auto refused = Make("actor-host7", Keys(), run);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("per-run grants only"), std::string::npos)
      << refused.status().ToString();
  EXPECT_NE(refused.status().message().find("clrvis security grant"), std::string::npos);
  // the standing permissions given as if they were a run's: Fast DDS grants nothing in the run
  auto stolen = MakeOk("actor-host7", Keys(), run, standing);
  ASSERT_TRUE(stolen);
  EXPECT_FALSE(dds::Writer<msg::LabelFrame>::Create(stolen.get()).ok());
  EXPECT_FALSE(dds::Writer<msg::NodeStatus>::Create(stolen.get()).ok());
  EXPECT_FALSE(dds::Reader<msg::SampleRequest>::Create(stolen.get()).ok());
  // and no participant of ours joins the partition they name
  EXPECT_FALSE(Make("learner", Keys(), dds::kNoRunPartition).ok());

  // granted this run: its frames reach the run's learner
  const std::string file = GrantedFile("actor-host7", run);
  ASSERT_FALSE(file.empty());
  auto actor = MakeOk("actor-host7", Keys(), run, file);
  auto learner = MakeOk("learner", Keys(), run);
  ASSERT_TRUE(actor && learner);
  EXPECT_TRUE(Delivered(actor.get(), learner.get(), testing::SampleLabelFrame(7)));

  // renewed, it keeps per-run grants only; a replayer or recorder never has them
  ASSERT_TRUE(cli::RenewIdentity({Keys(), "", "actor-host7", ""}).ok());
  EXPECT_TRUE(dds::GrantsPerRunOnly(standing).value());
  cli::IdentityOptions replayer{Keys(), "", "replayer-7", "replayer"};
  replayer.per_run_only = true;
  EXPECT_FALSE(cli::AddIdentity(replayer).ok());
  // an identity made without it: not
  EXPECT_FALSE(dds::GrantsPerRunOnly(dds::KeystoreFilesOf(Keys(), "actor").permissions).value());
}

}  // namespace
}  // namespace clrvis
