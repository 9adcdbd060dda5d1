// `clrvis record --out FILE.mcap [--topics T,...] [--config FILE]`: subscribes to the project's
// topics (all of them by default) with each topic's own QoS and writes what
// arrives to an MCAP file: one channel per topic (metadata: its QoS kind), the IDL text as
// the omgidl schema of each type, the serialized payload as sent (cdr), log time = arrival
// (system clock, ns), publish time = the writer's source timestamp. A chunk goes to disk at
// least every second, so a recorder killed outright leaves a file readable up to then.
// Stops on Ctrl-C / SIGTERM or after --duration seconds.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <set>

#include "core/dds/participant.h"
#include "core/dds/raw.h"
#include "core/dds/topics.h"
#include "core/mcap/mcap.h"
#include "deploy/capture_topics.h"
#include "deploy/cli.h"
#include "deploy/run_config.h"

namespace clrvis {
const char* IdlText();  // idl/embed_idl.cmake
}

namespace clrvis::cli {
namespace {

namespace fdds = eprosima::fastdds::dds;
std::atomic<bool> stop_recording{false};
void OnSignal(int) { stop_recording.store(true); }

struct RecordArgs {
  std::string out, config;
  std::vector<std::string> topics;
  int domain = -1;
  std::string partition, discovery_server;
  std::vector<std::string> peers;
  double duration_s = 0;
  std::string compression = "zstd";
};

int Record(const RecordArgs& args) {
  dds::ParticipantOptions po;
  if (!args.config.empty()) {
    auto config = LoadRunConfig(args.config);
    if (!config.ok()) return Fail("record", config.status(), 2);
    po.profile_file = config->dds.profile_file;
    po.profile_name = config->dds.profile;
    po.domain_id = config->dds.domain_id;
    po.peers = config->dds.peers;
    po.discovery_server = config->dds.discovery_server;
  }
  if (args.domain >= 0) po.domain_id = args.domain;
  if (!args.peers.empty()) po.peers = args.peers;
  if (!args.discovery_server.empty()) po.discovery_server = args.discovery_server;
  po.partition = args.partition;
  po.name = "recorder";
  std::vector<CaptureTopic> topics;
  const std::set<std::string> wanted(args.topics.begin(), args.topics.end());
  for (const CaptureTopic& t : CaptureTopics()) {
    if (wanted.empty() || wanted.count(t.topic) != 0) topics.push_back(t);
  }
  if (topics.size() != (wanted.empty() ? CaptureTopics().size() : wanted.size())) {
    std::string known;
    for (const CaptureTopic& t : CaptureTopics()) known += " " + t.topic;
    return Fail("record",
                InvalidArgument("--topics names a topic a capture cannot hold; "
                                "these can:" +
                                known),
                2);
  }
  auto participant = dds::Participant::Create(po);
  if (!participant.ok()) return Fail("record", participant.status());
  mcap::WriterOptions wo;
  wo.compression = args.compression;
  wo.profile = "clrvis";
  auto writer = mcap::McapWriter::Open(args.out, wo);
  if (!writer.ok()) return Fail("record", writer.status(), 2);

  struct Channel {
    fdds::DataReader* reader = nullptr;
    fdds::ReadCondition* condition = nullptr;
    uint16_t id = 0;
    uint32_t sequence = 0;
    std::string topic;
  };
  std::vector<Channel> channels;
  std::map<std::string, uint16_t> schemas;
  fdds::WaitSet waitset;
  for (const CaptureTopic& t : topics) {
    auto topic = (*participant)->GetTopic(t.topic, t.NewRawType());
    if (!topic.ok()) return Fail("record", topic.status());
    Channel c;
    c.topic = t.topic;
    c.reader = (*participant)->subscriber()->create_datareader(*topic, dds::ReaderQos(t.kind));
    if (c.reader == nullptr) return Fail("record", Internal("cannot read '" + t.topic + "'"));
    c.condition = c.reader->create_readcondition(fdds::NOT_READ_SAMPLE_STATE, fdds::ANY_VIEW_STATE,
                                                 fdds::ANY_INSTANCE_STATE);
    waitset.attach_condition(*c.condition);
    if (schemas.count(t.type_name) == 0) {
      schemas[t.type_name] = *(*writer)->AddSchema(t.type_name, "omgidl", IdlText());
    }
    c.id = *(*writer)->AddChannel(t.topic, schemas[t.type_name], "cdr",
                                  {{"qos", dds::TopicKindName(t.kind)}});
    channels.push_back(c);
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::printf("record: %zu topics on domain %d, partition '%s' -> %s\n", channels.size(),
              po.domain_id, po.partition.c_str(), args.out.c_str());
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  auto last_flush = start;
  uint64_t total = 0;
  dds::RawSample sample;
  fdds::SampleInfo info;
  Status error;
  // everything the readers hold now, to the file
  auto drain = [&] {
    for (Channel& c : channels) {
      while (error.ok() && c.reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        mcap::Message m;
        m.channel_id = c.id;
        m.sequence = c.sequence++;
        m.log_time = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                               std::chrono::system_clock::now().time_since_epoch())
                                               .count());
        m.publish_time = static_cast<uint64_t>(info.source_timestamp.to_ns());
        m.data.assign(sample.bytes.begin(), sample.bytes.end());
        error = (*writer)->Write(m);
        ++total;
      }
    }
  };
  while (!stop_recording.load() && error.ok()) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (args.duration_s > 0 && elapsed >= args.duration_s) break;
    fdds::ConditionSeq active;
    waitset.wait(active, eprosima::fastrtps::Duration_t(0, 100000000));
    drain();
    if (std::chrono::steady_clock::now() - last_flush >= std::chrono::seconds(1)) {
      if (error.ok()) error = (*writer)->Flush();
      last_flush = std::chrono::steady_clock::now();
    }
  }
  // what arrived (and was acknowledged to its writer) before the stop is in the capture too
  drain();
  for (Channel& c : channels) {
    waitset.detach_condition(*c.condition);
    c.reader->delete_readcondition(c.condition);
    (*participant)->subscriber()->delete_datareader(c.reader);
  }
  if (error.ok()) error = (*writer)->Close();
  if (!error.ok()) return Fail("record", error);
  std::printf("record: %llu messages written to %s\n", static_cast<unsigned long long>(total),
              args.out.c_str());
  return 0;
}

}  // namespace

void AddRecordCommand(CLI::App* app) {
  auto args = std::make_shared<RecordArgs>();
  auto* cmd = app->add_subcommand(
      "record", "Record the project's topics to an MCAP capture (Ctrl-C stops and closes it)");
  cmd->add_option("--out", args->out, "the capture to write (.mcap)")->required();
  cmd->add_option("--topics", args->topics, "topics to record (default: all)")->delimiter(',');
  cmd->add_option("--config", args->config, "take dds settings from this run config");
  cmd->add_option("--domain", args->domain, "DDS domain");
  cmd->add_option("--partition", args->partition,
                  "DDS partition of the run (clrvis run prints it)");
  cmd->add_option("--peers", args->peers, "hosts to discover by unicast")->delimiter(',');
  cmd->add_option("--discovery-server", args->discovery_server, "HOST:PORT of a discovery server");
  cmd->add_option("--duration", args->duration_s, "stop after this many seconds (0: on Ctrl-C)");
  cmd->add_option("--compression", args->compression, "zstd or none")
      ->check(CLI::IsMember({"zstd", "none"}))
      ->capture_default_str();
  cmd->callback([args] {
    RecordArgs a = *args;
    if (a.compression == "none") a.compression.clear();
    ExitCode() = Record(a);
  });
}

}  // namespace clrvis::cli
