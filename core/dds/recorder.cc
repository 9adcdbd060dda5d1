#include "core/dds/recorder.h"

#include <chrono>
#include <cstdio>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <set>

#include "core/clock.h"
#include "core/dds/capture_topics.h"
#include "core/dds/endpoint.h"
#include "core/dds/peer_watch.h"
#include "core/dds/raw.h"
#include "core/dds/roles.h"
#include "core/dds/topics.h"
#include "core/mcap/mcap.h"
#include "idl/idl_text.h"

namespace clrvis::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

// One participant and its readers, one per recorded topic (in the capture's channel order).
// A stalled discovery gives a new one; the capture stays.
struct Recorder::Session {
  struct Channel {
    std::unique_ptr<internal::ReaderMatches> matches;  // outlives the reader
    fdds::DataReader* reader = nullptr;
    fdds::ReadCondition* condition = nullptr;
  };
  std::unique_ptr<Participant> participant;
  std::vector<Channel> channels;
  fdds::WaitSet waitset;
  std::unique_ptr<PeerWatch> watch;  // once a participant of a run's node is discovered

  ~Session() {
    for (Channel& c : channels) {
      waitset.detach_condition(*c.condition);
      c.reader->delete_readcondition(c.condition);
      participant->subscriber()->delete_datareader(c.reader);
    }
  }
};

struct Recorder::Impl {
  struct Channel {
    CaptureTopic topic;
    uint16_t id = 0;
    uint32_t sequence = 0;
  };
  RecorderOptions options;
  SteadyClock clock;
  std::unique_ptr<mcap::McapWriter> writer;
  std::vector<Channel> channels;
  std::vector<std::string> topics;      // the channels' topic names
  std::vector<std::string> publishers;  // the run's node roles that publish one of them
  std::unique_ptr<Session> session;
  // the session a stall replaced, read on until the new one meets every role it has to: samples
  // sent while the new one's endpoints match are not lost
  std::unique_ptr<Session> previous;
  int restarts = 0;
  // the last sequence number recorded of each writer: a new session is handed a transient-local
  // writer's history again, and a sample both sessions received is recorded once
  std::map<rtps::GUID_t, rtps::SequenceNumber_t> last_of_writer;
  uint64_t written = 0, repeated = 0;

  StatusOr<std::unique_ptr<Session>> NewSession() {
    auto s = std::make_unique<Session>();
    ParticipantOptions o = options.participant;
    o.discovery_restarts = restarts;
    CLRVIS_ASSIGN_OR_RETURN(s->participant, Participant::Create(o));
    for (const Channel& c : channels) {
      CLRVIS_ASSIGN_OR_RETURN(auto* topic,
                              s->participant->GetTopic(c.topic.topic, c.topic.NewRawType()));
      Session::Channel sc;
      sc.matches = std::make_unique<internal::ReaderMatches>(s->participant.get(), c.topic.topic);
      sc.reader = s->participant->subscriber()->create_datareader(
          topic, ReaderQos(c.topic.kind), sc.matches.get(),
          fdds::StatusMask::subscription_matched());
      if (sc.reader == nullptr) return Internal("cannot read '" + c.topic.topic + "'");
      sc.condition = sc.reader->create_readcondition(
          fdds::NOT_READ_SAMPLE_STATE, fdds::ANY_VIEW_STATE, fdds::ANY_INSTANCE_STATE);
      s->waitset.attach_condition(*sc.condition);
      s->channels.push_back(std::move(sc));
    }
    return s;
  }

  // Past the session's discovery deadline with a run's node role not met on a topic it
  // publishes (a DDS Security handshake that never finished: Fast DDS 2.9 retries none), a new
  // session; the old one is read on until the new one met every role.
  Status Watch() {
    Session& s = *session;
    if (previous != nullptr && s.watch != nullptr && s.watch->all_met()) {
      CLRVIS_RETURN_IF_ERROR(Drain());
      previous.reset();
    }
    if (s.watch == nullptr) {
      bool run_seen = false;
      for (const std::string& role : publishers) {
        run_seen |= !s.participant->DiscoveredOfRole(role).empty();
      }
      if (!run_seen) return Status::Ok();
      s.watch = WatchPublishersOf(s.participant.get(), topics,
                                  options.participant.discovery_deadline_s, &clock);
    }
    const Status stall = s.watch->Check();
    if (stall.ok()) return Status::Ok();
    std::fprintf(stderr, "record: %s: a new participant (%d)\n", stall.message().c_str(),
                 restarts + 1);
    ++restarts;
    CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<Session> next, NewSession());
    CLRVIS_RETURN_IF_ERROR(Drain());
    previous = std::move(session);  // one that stalled before it is closed now
    session = std::move(next);
    return Status::Ok();
  }

  // everything the sessions' readers hold now, to the capture
  Status Drain() {
    if (previous != nullptr) CLRVIS_RETURN_IF_ERROR(Drain(*previous));
    return Drain(*session);
  }
  Status Drain(Session& from) {
    RawSample sample;
    fdds::SampleInfo info;
    for (size_t k = 0; k < channels.size(); ++k) {
      Channel& c = channels[k];
      fdds::DataReader* reader = from.channels[k].reader;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        const rtps::GUID_t& writer_guid = info.sample_identity.writer_guid();
        const rtps::SequenceNumber_t& number = info.sample_identity.sequence_number();
        auto last = last_of_writer.find(writer_guid);
        if (last != last_of_writer.end() && !(last->second < number)) {
          ++repeated;
          continue;
        }
        last_of_writer[writer_guid] = number;
        mcap::Message m;
        m.channel_id = c.id;
        m.sequence = c.sequence++;
        m.log_time = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                               std::chrono::system_clock::now().time_since_epoch())
                                               .count());
        m.publish_time = static_cast<uint64_t>(info.source_timestamp.to_ns());
        m.data.assign(sample.bytes.begin(), sample.bytes.end());
        CLRVIS_RETURN_IF_ERROR(writer->Write(m));
        ++written;
      }
    }
    return Status::Ok();
  }
};

Recorder::Recorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Recorder::~Recorder() = default;

size_t Recorder::channels() const { return impl_->channels.size(); }
int Recorder::discovery_restarts() const { return impl_->restarts; }
uint64_t Recorder::messages() const { return impl_->written; }
uint64_t Recorder::repeated() const { return impl_->repeated; }

StatusOr<std::unique_ptr<Recorder>> Recorder::Open(const RecorderOptions& options) {
  std::vector<CaptureTopic> topics;
  const std::set<std::string> wanted(options.topics.begin(), options.topics.end());
  for (const CaptureTopic& t : CaptureTopics()) {
    if (wanted.empty() || wanted.count(t.topic) != 0) topics.push_back(t);
  }
  if (topics.size() != (wanted.empty() ? CaptureTopics().size() : wanted.size())) {
    std::string known;
    for (const CaptureTopic& t : CaptureTopics()) known += " " + t.topic;
    return InvalidArgument("--topics names a topic a capture cannot hold; these can:" + known);
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->restarts = options.participant.discovery_restarts;
  mcap::WriterOptions wo;
  wo.compression = options.compression;
  wo.profile = "clrvis";
  CLRVIS_ASSIGN_OR_RETURN(impl->writer, mcap::McapWriter::Open(options.out, wo));
  std::map<std::string, uint16_t> schemas;
  for (const CaptureTopic& t : topics) {
    if (schemas.count(t.type_name) == 0) {
      CLRVIS_ASSIGN_OR_RETURN(schemas[t.type_name],
                              impl->writer->AddSchema(t.type_name, "omgidl", IdlText()));
    }
    Impl::Channel c;
    c.topic = t;
    CLRVIS_ASSIGN_OR_RETURN(c.id, impl->writer->AddChannel(t.topic, schemas[t.type_name], "cdr",
                                                           {{"qos", TopicKindName(t.kind)}}));
    impl->channels.push_back(c);
    impl->topics.push_back(t.topic);
  }
  impl->publishers = NodePublishersOf(impl->topics);
  CLRVIS_ASSIGN_OR_RETURN(impl->session, impl->NewSession());
  return std::unique_ptr<Recorder>(new Recorder(std::move(impl)));
}

Status Recorder::Run(const std::atomic<bool>* stop) {
  Impl& r = *impl_;
  const auto start = std::chrono::steady_clock::now();
  auto last_flush = start;
  Status error;
  while (!(stop != nullptr && stop->load()) && error.ok()) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r.options.duration_s > 0 && elapsed >= r.options.duration_s) break;
    fdds::ConditionSeq active;
    r.session->waitset.wait(active, eprosima::fastrtps::Duration_t(0, 100000000));
    error = r.Drain();
    if (error.ok()) error = r.Watch();
    if (error.ok() && std::chrono::steady_clock::now() - last_flush >= std::chrono::seconds(1)) {
      error = r.writer->Flush();
      last_flush = std::chrono::steady_clock::now();
    }
  }
  // what arrived (and was acknowledged to its writer) before the stop is in the capture too
  if (error.ok()) error = r.Drain();
  if (error.ok()) error = r.writer->Close();
  return error;
}

}  // namespace clrvis::dds
