#include "core/dds/recorder.h"

#include <chrono>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <set>

#include "core/dds/capture_topics.h"
#include "core/dds/raw.h"
#include "core/dds/topics.h"
#include "core/mcap/mcap.h"
#include "idl/idl_text.h"

namespace clrvis::dds {

namespace fdds = eprosima::fastdds::dds;

struct Recorder::Impl {
  struct Channel {
    fdds::DataReader* reader = nullptr;
    fdds::ReadCondition* condition = nullptr;
    uint16_t id = 0;
    uint32_t sequence = 0;
  };
  RecorderOptions options;
  std::unique_ptr<Participant> participant;
  std::unique_ptr<mcap::McapWriter> writer;
  std::vector<Channel> channels;
  fdds::WaitSet waitset;

  ~Impl() {
    for (Channel& c : channels) {
      waitset.detach_condition(*c.condition);
      c.reader->delete_readcondition(c.condition);
      participant->subscriber()->delete_datareader(c.reader);
    }
  }

  // everything the readers hold now, to the capture
  Status Drain(uint64_t* messages) {
    RawSample sample;
    fdds::SampleInfo info;
    for (Channel& c : channels) {
      while (c.reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        mcap::Message m;
        m.channel_id = c.id;
        m.sequence = c.sequence++;
        m.log_time = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                               std::chrono::system_clock::now().time_since_epoch())
                                               .count());
        m.publish_time = static_cast<uint64_t>(info.source_timestamp.to_ns());
        m.data.assign(sample.bytes.begin(), sample.bytes.end());
        CLRVIS_RETURN_IF_ERROR(writer->Write(m));
        ++*messages;
      }
    }
    return Status::Ok();
  }
};

Recorder::Recorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Recorder::~Recorder() = default;

size_t Recorder::channels() const { return impl_->channels.size(); }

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
  CLRVIS_ASSIGN_OR_RETURN(impl->participant, Participant::Create(options.participant));
  mcap::WriterOptions wo;
  wo.compression = options.compression;
  wo.profile = "clrvis";
  CLRVIS_ASSIGN_OR_RETURN(impl->writer, mcap::McapWriter::Open(options.out, wo));
  std::map<std::string, uint16_t> schemas;
  for (const CaptureTopic& t : topics) {
    CLRVIS_ASSIGN_OR_RETURN(auto* topic, impl->participant->GetTopic(t.topic, t.NewRawType()));
    Impl::Channel c;
    c.reader = impl->participant->subscriber()->create_datareader(topic, ReaderQos(t.kind));
    if (c.reader == nullptr) return Internal("cannot read '" + t.topic + "'");
    c.condition = c.reader->create_readcondition(fdds::NOT_READ_SAMPLE_STATE, fdds::ANY_VIEW_STATE,
                                                 fdds::ANY_INSTANCE_STATE);
    impl->waitset.attach_condition(*c.condition);
    if (schemas.count(t.type_name) == 0) {
      CLRVIS_ASSIGN_OR_RETURN(schemas[t.type_name],
                              impl->writer->AddSchema(t.type_name, "omgidl", IdlText()));
    }
    CLRVIS_ASSIGN_OR_RETURN(c.id, impl->writer->AddChannel(t.topic, schemas[t.type_name], "cdr",
                                                           {{"qos", TopicKindName(t.kind)}}));
    impl->channels.push_back(c);
  }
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
    r.waitset.wait(active, eprosima::fastrtps::Duration_t(0, 100000000));
    error = r.Drain(&messages_);
    if (error.ok() && std::chrono::steady_clock::now() - last_flush >= std::chrono::seconds(1)) {
      error = r.writer->Flush();
      last_flush = std::chrono::steady_clock::now();
    }
  }
  // what arrived (and was acknowledged to its writer) before the stop is in the capture too
  if (error.ok()) error = r.Drain(&messages_);
  if (error.ok()) error = r.writer->Close();
  return error;
}

}  // namespace clrvis::dds
