#include "core/dds/replayer.h"

#include <algorithm>
#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <set>
#include <thread>

#include "core/dds/capture_topics.h"
#include "core/dds/raw.h"
#include "core/dds/topics.h"
#include "core/mcap/mcap.h"

namespace clrvis::dds {

namespace fdds = eprosima::fastdds::dds;

struct Replayer::Impl {
  ReplayOptions options;
  std::unique_ptr<mcap::McapReader> reader;
  std::unique_ptr<Participant> participant;
  std::map<uint16_t, fdds::DataWriter*> writers;  // by channel id

  ~Impl() {
    for (const auto& [id, w] : writers) participant->publisher()->delete_datawriter(w);
  }

  const std::string& Topic(uint16_t channel) const { return reader->channels().at(channel).topic; }

  Status WaitForReaders(const std::atomic<bool>* stop) {
    const auto deadline =
        std::chrono::steady_clock::now() +
        std::chrono::milliseconds(static_cast<int64_t>(options.wait_timeout_s * 1000));
    for (const auto& [id, w] : writers) {
      fdds::PublicationMatchedStatus matched;
      for (;;) {
        w->get_publication_matched_status(matched);
        if (matched.current_count >= options.wait_readers) break;
        if (stop != nullptr && stop->load()) return Status::Ok();
        if (std::chrono::steady_clock::now() > deadline) {
          return DeadlineExceeded("'" + Topic(id) + "' has " +
                                  std::to_string(matched.current_count) + " of " +
                                  std::to_string(options.wait_readers) + " readers after " +
                                  std::to_string(options.wait_timeout_s) + " s");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    return Status::Ok();
  }
};

Replayer::Replayer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Replayer::~Replayer() = default;

const std::string& Replayer::truncation() const { return impl_->reader->truncation(); }

StatusOr<std::unique_ptr<Replayer>> Replayer::Open(const ReplayOptions& options) {
  if (!(options.rate > 0)) return InvalidArgument("--rate must be > 0");
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  CLRVIS_ASSIGN_OR_RETURN(impl->reader, mcap::McapReader::Open(options.file));
  CLRVIS_ASSIGN_OR_RETURN(impl->participant, Participant::Create(options.participant));
  // a writer per replayed channel, with the topic's QoS
  const std::set<std::string> wanted(options.topics.begin(), options.topics.end());
  for (const auto& [id, channel] : impl->reader->channels()) {
    if (!wanted.empty() && wanted.count(channel.topic) == 0) continue;
    const CaptureTopic* t = FindCaptureTopic(channel.topic);
    if (t == nullptr) {
      return InvalidArgument("channel '" + channel.topic + "' is not a topic of this project");
    }
    CLRVIS_ASSIGN_OR_RETURN(auto* topic, impl->participant->GetTopic(t->topic, t->NewRawType()));
    fdds::DataWriter* w =
        impl->participant->publisher()->create_datawriter(topic, WriterQos(t->kind));
    if (w == nullptr) return Internal("cannot write '" + t->topic + "'");
    impl->writers[id] = w;
  }
  if (impl->writers.empty()) return InvalidArgument("no channel to replay");
  return std::unique_ptr<Replayer>(new Replayer(std::move(impl)));
}

Status Replayer::Run(const std::atomic<bool>* stop) {
  Impl& r = *impl_;
  const ReplayOptions& o = r.options;
  CLRVIS_RETURN_IF_ERROR(r.WaitForReaders(stop));
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(o.delay_s * 1000)));
  // the messages in log-time order (a capture's chunks may overlap in time)
  std::vector<mcap::Message> messages;
  uint64_t first = UINT64_MAX;
  CLRVIS_RETURN_IF_ERROR(r.reader->ReadMessages([&](const mcap::Message& m) {
    first = std::min(first, m.log_time);
    if (r.writers.count(m.channel_id) != 0) messages.push_back(m);
    return true;
  }));
  std::stable_sort(
      messages.begin(), messages.end(),
      [](const mcap::Message& a, const mcap::Message& b) { return a.log_time < b.log_time; });
  const auto begin = std::chrono::steady_clock::now();
  RawSample sample;
  for (const mcap::Message& m : messages) {
    if (stop != nullptr && stop->load()) break;
    const double at = static_cast<double>(m.log_time - first) / 1e9;
    if (at < o.start_s || (o.end_s >= 0 && at > o.end_s)) continue;
    if (!o.fast) {
      std::this_thread::sleep_until(
          begin + std::chrono::nanoseconds(static_cast<int64_t>((at - o.start_s) / o.rate * 1e9)));
    }
    sample.bytes.assign(m.data.begin(), m.data.end());
    if (!r.writers[m.channel_id]->write(&sample)) {
      return Unavailable("writing message " + std::to_string(m.sequence) + " of '" +
                         r.Topic(m.channel_id) + "' failed");
    }
    ++sent_;
  }
  if (o.fast) {
    for (const auto& [id, w] : r.writers) {
      w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(60, 0));
    }
  }
  return Status::Ok();
}

}  // namespace clrvis::dds
