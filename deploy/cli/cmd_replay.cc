// `clrvis replay FILE.mcap [--rate R | --as-fast-as-possible] [--topics T,...] [--start S]
// [--end S] [--wait-readers N]`: a capture's messages published again in log-time order, each
// with its topic's QoS and its payload as recorded (core/dds/replayer.h). Under DDS Security
// (--keystore) only into a capture partition (capture-*, core/dds/roles.h), where no run ever is:
// the replayer identity's permissions grant nothing else, and a run's nodes never take its
// samples.
#include <csignal>
#include <cstdio>

#include "core/dds/replayer.h"
#include "core/dds/roles.h"
#include "deploy/cli/cli.h"

namespace clrvis::cli {
namespace {

std::atomic<bool> stop_replay{false};
void OnReplaySignal(int) { stop_replay.store(true); }

struct ReplayArgs {
  dds::ReplayOptions replay;
  int domain = 0;
  std::string partition;
  std::string keystore;
  std::string run_id;
  bool loopback_only = false;
};

int Replay(const ReplayArgs& args) {
  dds::ReplayOptions o = args.replay;
  if (!args.keystore.empty() && !dds::IsCapturePartition(args.partition)) {
    return Fail("replay",
                InvalidArgument(std::string("with a keystore a capture is replayed into a capture "
                                            "partition only (--partition ") +
                                dds::kCapturePartitionPrefix + "NAME), not '" + args.partition +
                                "': the replayer's permissions grant no other, and no run's "
                                "partition is one"),
                2);
  }
  dds::DdsOverrides dds;
  dds.domain_id = args.domain;
  dds.partition = args.partition;
  dds.keystore = args.keystore;
  dds.run_id = args.run_id;
  dds.loopback_only = args.loopback_only;
  o.participant =
      dds::ParticipantOptionsFor(DdsConfig{}, SecurityConfig{}, dds, "replay", "replayer");
  auto replayer = dds::Replayer::Open(o);
  if (!replayer.ok()) return Fail("replay", replayer.status(), 2);
  if (!(*replayer)->truncation().empty()) {
    std::fprintf(stderr, "replay: %s was cut short (%s): replaying what it holds\n", o.file.c_str(),
                 (*replayer)->truncation().c_str());
  }
  std::signal(SIGINT, OnReplaySignal);
  std::signal(SIGTERM, OnReplaySignal);
  if (Status s = (*replayer)->Run(&stop_replay); !s.ok()) return Fail("replay", s);
  std::printf("replay: %llu messages sent from %s\n",
              static_cast<unsigned long long>((*replayer)->sent()), o.file.c_str());
  return 0;
}

}  // namespace

void AddReplayCommand(CLI::App* app) {
  auto args = std::make_shared<ReplayArgs>();
  auto* cmd = app->add_subcommand(
      "replay", "Publish a capture's messages in log-time order with their topics' QoS");
  cmd->add_option("file", args->replay.file, "the capture (.mcap)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* rate = cmd->add_option("--rate", args->replay.rate, "speed-up of the recorded timing")
                   ->capture_default_str();
  cmd->add_flag("--as-fast-as-possible", args->replay.fast,
                "no gaps; wait for every acknowledgement at the end")
      ->excludes(rate);
  cmd->add_option("--topics", args->replay.topics, "topics to replay (default: all)")
      ->delimiter(',');
  cmd->add_option("--start", args->replay.start_s,
                  "seconds after the capture's first message to start at");
  cmd->add_option("--end", args->replay.end_s,
                  "seconds after the capture's first message to stop at");
  cmd->add_option("--wait-readers", args->replay.wait_readers, "readers each topic waits for")
      ->capture_default_str();
  cmd->add_option("--delay", args->replay.delay_s,
                  "seconds between the readers matching and the first message")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--domain", args->domain, "DDS domain")->capture_default_str();
  cmd->add_option("--partition", args->partition, "DDS partition");
  cmd->add_option(
      "--keystore", args->keystore,
      "DDS Security keystore: replays as its 'replayer' identity (made by `security add "
      "DIR replayer --role replayer`) into a capture partition (capture-NAME), to "
      "that keystore's recorders only");
  cmd->add_flag("--loopback-only", args->loopback_only, "UDP on 127.0.0.1 only");
  cmd->add_option("--run-id", args->run_id,
                  "publish as a replayer of the run with this id (its nodes take its samples)");
  cmd->callback([args] { ExitCode() = Replay(*args); });
}

}  // namespace clrvis::cli
