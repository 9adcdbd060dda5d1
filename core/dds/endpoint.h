// Writer<T> and Reader<T>: typed DataWriter / DataReader of one project topic, created with
// the QoS of that topic (core/dds/topics.h) on a Participant that outlives them.
//
// Write() and Take() may be called from any one thread at a time per object. Nothing of the
// project's logic runs on Fast DDS listener threads: readers are drained by their owner,
// typically from a TakeLoop (a writer's listener only records which readers it matched).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "core/dds/participant.h"
#include "core/dds/topics.h"
#include "core/status.h"

namespace clrvis::dds {

namespace internal {
inline eprosima::fastrtps::Duration_t ToDuration(std::chrono::milliseconds ms) {
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms.count() / 1000),
                                        static_cast<uint32_t>((ms.count() % 1000) * 1000000));
}
inline std::chrono::nanoseconds ToChrono(const eprosima::fastrtps::Duration_t& d) {
  return std::chrono::seconds(d.seconds) + std::chrono::nanoseconds(d.nanosec);
}
// A reader or writer Fast DDS would not delete (it still has loans or conditions attached):
// said, for the participant deletes it with the rest.
inline void SayNotDeleted(const char* what, const char* topic) {
  std::fprintf(stderr, "dds: the %s of '%s' could not be deleted\n", what, topic);
}

// The remote endpoints one endpoint (of topic `topic`) has matched, by their GUID, each counted
// into its participant's matched roles (Participant::MatchedRoles, MatchedRolesOn). Kept by
// Fast DDS's listener thread (the project's listeners record, nothing else).
class MatchSet {
 public:
  MatchSet(Participant* participant, std::string topic)
      : participant_(participant), topic_(std::move(topic)) {}
  void Record(const eprosima::fastrtps::rtps::InstanceHandle_t& remote, int32_t change) {
    const auto guid = eprosima::fastrtps::rtps::iHandle2GUID(remote);
    std::lock_guard<std::mutex> lock(mutex_);
    if (change > 0 && matched_.insert(guid).second) {
      participant_->CountMatch(topic_, PrefixOfGuid(guid), +1);
    }
    if (change < 0 && matched_.erase(guid) != 0) {
      participant_->CountMatch(topic_, PrefixOfGuid(guid), -1);
    }
  }
  // the participants (GUID prefixes) of the matched endpoints, one entry per endpoint
  std::vector<GuidPrefix> Participants() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<GuidPrefix> out;
    for (const auto& guid : matched_) out.push_back(PrefixOfGuid(guid));
    return out;
  }

 private:
  Participant* participant_;
  std::string topic_;
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GUID_t> matched_;
};

// A writer's matched readers.
class Matches : public eprosima::fastdds::dds::DataWriterListener, public MatchSet {
 public:
  using MatchSet::MatchSet;
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    Record(s.last_subscription_handle, s.current_count_change);
  }
};

// A reader's matched writers.
class ReaderMatches : public eprosima::fastdds::dds::DataReaderListener, public MatchSet {
 public:
  using MatchSet::MatchSet;
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    Record(s.last_publication_handle, s.current_count_change);
  }
};

// Why a writer or reader of `topic` could not be made: under DDS Security most likely the
// identity's permissions (a keystore made before its role was granted the topic).
inline Status EndpointRefused(const Participant& participant, const char* kind,
                              const std::string& topic) {
  std::string why = std::string("cannot create DDS ") + kind + " on topic '" + topic + "'";
  if (!participant.options().keystore.empty()) {
    why += ": the permissions of identity '" + participant.options().identity +
           "' may not grant it (signed before its role took this topic?): sign them again with "
           "`clrvis security renew KEYSTORE NAME`, or run with --permissions-ca";
  }
  return Internal(why);
}

}  // namespace internal

template <typename T>
class Writer {
 public:
  static StatusOr<std::unique_ptr<Writer>> Create(Participant* participant) {
    using Traits = TopicTraits<T>;
    CLRVIS_ASSIGN_OR_RETURN(auto* topic,
                            participant->GetTopic(Traits::kName, new typename Traits::PubSubType));
    auto matches = std::make_unique<internal::Matches>(participant, Traits::kName);
    auto* writer = participant->publisher()->create_datawriter(
        topic, WriterQos(Traits::kKind), matches.get(),
        eprosima::fastdds::dds::StatusMask::publication_matched());
    if (writer == nullptr) {
      return internal::EndpointRefused(*participant, "writer", Traits::kName);
    }
    return std::unique_ptr<Writer>(new Writer(participant, writer, std::move(matches)));
  }

  // the listener detached first: no match callback runs while the writer goes
  ~Writer() {
    (void)writer_->set_listener(nullptr);
    if (participant_->publisher()->delete_datawriter(writer_) != ReturnCode_t::RETCODE_OK) {
      internal::SayNotDeleted("writer", TopicTraits<T>::kName);
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Publishes one sample. Fails if a reliable keep-all history stayed full for the topic's
  // blocking time (the slowest reader is that far behind). Fast DDS 2.9.1 now and then gives
  // up on a write into a full keep-all history within milliseconds, although the next write
  // finds room (measured: 1 in ~5 runs of bench/dds_bench's 20,000 frames): such a write is
  // tried again until the blocking time has passed, and counted (write_retries).
  Status Write(const T& sample) {
    using eprosima::fastrtps::types::ReturnCode_t;
    const auto deadline = std::chrono::steady_clock::now() + blocking_;
    for (;;) {
      const ReturnCode_t rc = writer_->write(const_cast<T*>(&sample),
                                             eprosima::fastrtps::rtps::c_InstanceHandle_Unknown);
      if (rc == ReturnCode_t::RETCODE_OK) return Status::Ok();
      const bool full =
          rc == ReturnCode_t::RETCODE_TIMEOUT || rc == ReturnCode_t::RETCODE_OUT_OF_RESOURCES;
      if (!full || std::chrono::steady_clock::now() >= deadline) {
        return Unavailable(std::string("DDS write on '") + TopicTraits<T>::kName +
                           "' failed (Fast DDS return code " + std::to_string(rc()) +
                           (full ? ": the history stayed full past its blocking time)" : ")"));
      }
      ++write_retries_;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  // writes Fast DDS refused before their blocking time had passed, and were tried again
  uint64_t write_retries() const { return write_retries_.load(); }

  // Number of readers currently matched.
  int Matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  // The roles of the participants of the matched readers (Participant::RoleOfPeer; "" for one
  // not known as a participant of the run), one entry per reader.
  std::vector<std::string> ReaderRoles() const {
    std::vector<std::string> roles;
    for (const GuidPrefix& p : matches_->Participants())
      roles.push_back(participant_->RoleOfPeer(p));
    return roles;
  }
  // How many of `roles` have a matched reader: roles, not endpoints, so neither a recorder nor
  // a second reader of one role (a stranger's, a node's predecessor's) stands in for another.
  int RolesMatched(const std::vector<std::string>& roles) const {
    const std::vector<std::string> matched = ReaderRoles();
    int n = 0;
    for (const std::string& role : roles) {
      if (std::find(matched.begin(), matched.end(), role) != matched.end()) ++n;
    }
    return n;
  }

  // Waits until at least `count` readers are matched.
  Status WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (Matched() < count) {
      if (std::chrono::steady_clock::now() >= deadline) {
        return DeadlineExceeded(std::string("no ") + std::to_string(count) +
                                " reader(s) matched on '" + TopicTraits<T>::kName + "' within " +
                                std::to_string(timeout.count()) + " ms");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return Status::Ok();
  }

  // Waits until every matched reliable reader acknowledged every sample written so far.
  Status WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    if (writer_->wait_for_acknowledgments(internal::ToDuration(timeout)) !=
        ReturnCode_t::RETCODE_OK) {
      return DeadlineExceeded(std::string("samples on '") + TopicTraits<T>::kName +
                              "' not acknowledged within " + std::to_string(timeout.count()) +
                              " ms");
    }
    return Status::Ok();
  }

  eprosima::fastdds::dds::DataWriter* raw() { return writer_; }

 private:
  Writer(Participant* participant, eprosima::fastdds::dds::DataWriter* writer,
         std::unique_ptr<internal::Matches> matches)
      : participant_(participant),
        matches_(std::move(matches)),
        writer_(writer),
        blocking_(internal::ToChrono(writer->get_qos().reliability().max_blocking_time)) {}

  Participant* participant_;
  std::unique_ptr<internal::Matches> matches_;  // outlives writer_ (deleted in ~Writer)
  eprosima::fastdds::dds::DataWriter* writer_;
  std::chrono::nanoseconds blocking_;  // the topic's max_blocking_time
  std::atomic<uint64_t> write_retries_{0};
};

template <typename T>
class Reader {
 public:
  static StatusOr<std::unique_ptr<Reader>> Create(Participant* participant) {
    using Traits = TopicTraits<T>;
    CLRVIS_ASSIGN_OR_RETURN(auto* topic,
                            participant->GetTopic(Traits::kName, new typename Traits::PubSubType));
    auto matches = std::make_unique<internal::ReaderMatches>(participant, Traits::kName);
    auto* reader = participant->subscriber()->create_datareader(
        topic, ReaderQos(Traits::kKind), matches.get(),
        eprosima::fastdds::dds::StatusMask::subscription_matched());
    if (reader == nullptr) {
      return internal::EndpointRefused(*participant, "reader", Traits::kName);
    }
    return std::unique_ptr<Reader>(new Reader(participant, reader, std::move(matches)));
  }

  // the listener detached first: no match callback runs while the reader goes
  ~Reader() {
    (void)reader_->set_listener(nullptr);
    if (participant_->subscriber()->delete_datareader(reader_) != ReturnCode_t::RETCODE_OK) {
      internal::SayNotDeleted("reader", TopicTraits<T>::kName);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes the next valid sample into *out; false when none is waiting. Samples that carry
  // only an instance-state change (no data) are skipped, and so are those the participant does
  // not accept from their writer (core/dds/run_identity.h).
  bool TakeNext(T* out, eprosima::fastdds::dds::SampleInfo* info = nullptr) {
    eprosima::fastdds::dds::SampleInfo local;
    eprosima::fastdds::dds::SampleInfo* i = info != nullptr ? info : &local;
    while (reader_->take_next_sample(out, i) == ReturnCode_t::RETCODE_OK) {
      if (!i->valid_data) continue;
      const std::string* claimed = nullptr;
      if constexpr (std::is_same_v<T, msg::NodeStatus>) claimed = &out->role();
      if (participant_->Accepts(i->publication_handle, TopicTraits<T>::kName, claimed)) {
        return true;
      }
    }
    return false;
  }

  // Waits up to `timeout` for a sample and takes it.
  Status TakeWithin(std::chrono::milliseconds timeout, T* out) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!TakeNext(out)) {
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::steady_clock::duration::zero()) {
        return DeadlineExceeded(std::string("no sample on '") + TopicTraits<T>::kName +
                                "' within " + std::to_string(timeout.count()) + " ms");
      }
      reader_->wait_for_unread_message(
          internal::ToDuration(std::min(std::chrono::duration_cast<std::chrono::milliseconds>(left),
                                        std::chrono::milliseconds(100))));
    }
    return Status::Ok();
  }

  Participant* participant() const { return participant_; }

  int Matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  // Waits until at least `count` writers are matched.
  Status WaitForWriters(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (Matched() < count) {
      if (std::chrono::steady_clock::now() >= deadline) {
        return DeadlineExceeded(std::string("no ") + std::to_string(count) +
                                " writer(s) matched on '" + TopicTraits<T>::kName + "' within " +
                                std::to_string(timeout.count()) + " ms");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return Status::Ok();
  }

  eprosima::fastdds::dds::DataReader* raw() { return reader_; }

 private:
  Reader(Participant* participant, eprosima::fastdds::dds::DataReader* reader,
         std::unique_ptr<internal::ReaderMatches> matches)
      : participant_(participant), matches_(std::move(matches)), reader_(reader) {}

  Participant* participant_;
  std::unique_ptr<internal::ReaderMatches> matches_;  // outlives reader_ (deleted in ~Reader)
  eprosima::fastdds::dds::DataReader* reader_;
};

}  // namespace clrvis::dds
