// `clrvis replay FILE.mcap [--rate R | --as-fast-as-possible] [--topics T,...] [--start S]
// [--end S] [--wait-readers N]`: publishes a capture's messages in log-time order, each on
// its topic with the topic's own QoS and its payload exactly as recorded. It first waits until
// every replayed topic has N matched readers (and --delay more, for the readers to match the
// replay's writers back); at --rate R the gaps between log times are kept
// (divided by R); --as-fast-as-possible sends without gaps and, at the end, waits until every
// reliable reader acknowledged everything (for tests). --start/--end: seconds from the
// capture's first message (of any topic).
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "core/dds/participant.h"
#include "core/dds/raw.h"
#include "core/dds/topics.h"
#include "core/mcap/mcap.h"
#include "deploy/capture_topics.h"
#include "deploy/cli.h"

namespace clrvis::cli {
namespace {

namespace fdds = eprosima::fastdds::dds;
std::atomic<bool> stop_replay{false};
void OnReplaySignal(int) { stop_replay.store(true); }

struct ReplayArgs {
  std::string file;
  double rate = 1.0;
  bool fast = false;
  std::vector<std::string> topics;
  double start_s = 0, end_s = -1;
  int wait_readers = 1;
  int domain = 0;
  std::string partition;
  double wait_timeout_s = 60;
  double delay_s = 0.5;
};

int Replay(const ReplayArgs& args) {
  if (!(args.rate > 0)) return Fail("replay", InvalidArgument("--rate must be > 0"), 2);
  auto reader = mcap::McapReader::Open(args.file);
  if (!reader.ok()) return Fail("replay", reader.status(), 2);
  if (!(*reader)->truncation().empty()) {
    std::fprintf(stderr, "replay: %s was cut short (%s): replaying what it holds\n",
                 args.file.c_str(), (*reader)->truncation().c_str());
  }
  dds::ParticipantOptions po;
  po.domain_id = args.domain;
  po.partition = args.partition;
  po.name = "replay";
  auto participant = dds::Participant::Create(po);
  if (!participant.ok()) return Fail("replay", participant.status());
  // a writer per replayed channel, with the topic's QoS
  const std::set<std::string> wanted(args.topics.begin(), args.topics.end());
  std::map<uint16_t, fdds::DataWriter*> writers;
  for (const auto& [id, channel] : (*reader)->channels()) {
    if (!wanted.empty() && wanted.count(channel.topic) == 0) continue;
    const CaptureTopic* t = FindCaptureTopic(channel.topic);
    if (t == nullptr) {
      return Fail("replay", InvalidArgument("channel '" + channel.topic +
                                            "' is not a topic of this project"), 2);
    }
    auto topic = (*participant)->GetTopic(t->topic, t->NewRawType());
    if (!topic.ok()) return Fail("replay", topic.status());
    fdds::DataWriter* w =
        (*participant)->publisher()->create_datawriter(*topic, dds::WriterQos(t->kind));
    if (w == nullptr) return Fail("replay", Internal("cannot write '" + t->topic + "'"));
    writers[id] = w;
  }
  if (writers.empty()) return Fail("replay", InvalidArgument("no channel to replay"), 2);
  std::signal(SIGINT, OnReplaySignal);
  std::signal(SIGTERM, OnReplaySignal);
  // wait for the readers
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(args.wait_timeout_s * 1000));
  for (const auto& [id, w] : writers) {
    fdds::PublicationMatchedStatus matched;
    for (;;) {
      w->get_publication_matched_status(matched);
      if (matched.current_count >= args.wait_readers || stop_replay.load()) break;
      if (std::chrono::steady_clock::now() > deadline) {
        return Fail("replay", DeadlineExceeded("'" + (*reader)->channels().at(id).topic + "' has " +
                                               std::to_string(matched.current_count) + " of " +
                                               std::to_string(args.wait_readers) +
                                               " readers after " +
                                               std::to_string(args.wait_timeout_s) + " s"));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // a writer sees its readers before they see it, and a best-effort reader (NodeStatus)
  // drops what comes from a writer it has not matched yet: give them --delay to match back
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(args.delay_s * 1000)));
  // the messages in log-time order (a capture's chunks may overlap in time)
  // (--start/--end count from the capture's first message, whichever topics are replayed)
  std::vector<mcap::Message> messages;
  uint64_t first = UINT64_MAX;
  Status read = (*reader)->ReadMessages([&](const mcap::Message& m) {
    first = std::min(first, m.log_time);
    if (writers.count(m.channel_id) != 0) messages.push_back(m);
    return true;
  });
  if (!read.ok()) return Fail("replay", read, 2);
  std::stable_sort(messages.begin(), messages.end(),
                   [](const mcap::Message& a, const mcap::Message& b) { return a.log_time < b.log_time; });
  const auto begin = std::chrono::steady_clock::now();
  uint64_t sent = 0;
  dds::RawSample sample;
  for (const mcap::Message& m : messages) {
    if (stop_replay.load()) break;
    const double at = (m.log_time - first) / 1e9;
    if (at < args.start_s || (args.end_s >= 0 && at > args.end_s)) continue;
    if (!args.fast) {
      std::this_thread::sleep_until(begin + std::chrono::nanoseconds(static_cast<int64_t>(
                                                (at - args.start_s) / args.rate * 1e9)));
    }
    sample.bytes.assign(m.data.begin(), m.data.end());
    if (!writers[m.channel_id]->write(&sample)) {
      return Fail("replay", Unavailable("writing message " + std::to_string(m.sequence) + " of '" +
                                        (*reader)->channels().at(m.channel_id).topic + "' failed"));
    }
    ++sent;
  }
  if (args.fast) {
    for (const auto& [id, w] : writers) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(60, 0));
  }
  std::printf("replay: %llu messages sent from %s\n", static_cast<unsigned long long>(sent),
              args.file.c_str());
  for (const auto& [id, w] : writers) (*participant)->publisher()->delete_datawriter(w);
  return 0;
}

}  // namespace

void AddReplayCommand(CLI::App* app) {
  auto args = std::make_shared<ReplayArgs>();
  auto* cmd = app->add_subcommand(
      "replay", "Publish a capture's messages in log-time order with their topics' QoS");
  cmd->add_option("file", args->file, "the capture (.mcap)")->required()->check(CLI::ExistingFile);
  auto* rate = cmd->add_option("--rate", args->rate, "speed-up of the recorded timing")
                   ->capture_default_str();
  cmd->add_flag("--as-fast-as-possible", args->fast,
                "no gaps; wait for every acknowledgement at the end")
      ->excludes(rate);
  cmd->add_option("--topics", args->topics, "topics to replay (default: all)")->delimiter(',');
  cmd->add_option("--start", args->start_s, "seconds after the capture's first message to start at");
  cmd->add_option("--end", args->end_s, "seconds after the capture's first message to stop at");
  cmd->add_option("--wait-readers", args->wait_readers, "readers each topic waits for")
      ->capture_default_str();
  cmd->add_option("--delay", args->delay_s,
                  "seconds between the readers matching and the first message")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--domain", args->domain, "DDS domain")->capture_default_str();
  cmd->add_option("--partition", args->partition, "DDS partition");
  cmd->callback([args] { ExitCode() = Replay(*args); });
}

}  // namespace clrvis::cli
