// `clrvis record --out FILE.mcap [--topics T,...] [--config FILE]`: the run's topics (all of
// them by default) to an MCAP capture (core/dds/recorder.h); stops on Ctrl-C / SIGTERM or after
// --duration seconds.
#include <csignal>
#include <cstdio>

#include "core/dds/recorder.h"
#include "deploy/cli/cli.h"
#include "deploy/run/run_config.h"

namespace clrvis::cli {
namespace {

std::atomic<bool> stop_recording{false};
void OnSignal(int) { stop_recording.store(true); }

struct RecordArgs {
  std::string out, config;
  std::vector<std::string> topics;
  dds::DdsOverrides dds;
  double duration_s = 0;
  std::string compression = "zstd";
};

int Record(const RecordArgs& args) {
  DdsConfig dds;  // the defaults, or the config's dds and security sections
  SecurityConfig security;
  if (!args.config.empty()) {
    auto config = LoadRunConfig(args.config);
    if (!config.ok()) return Fail("record", config.status(), 2);
    dds = config->dds;
    security = config->security;
  }
  dds::RecorderOptions o;
  o.participant = dds::ParticipantOptionsFor(dds, security, args.dds, "recorder");
  if (Status s = dds::CheckSecureAcrossHosts(o.participant, args.dds.insecure); !s.ok()) {
    return Fail("record", s, 2);
  }
  o.out = args.out;
  o.topics = args.topics;
  o.compression = args.compression == "none" ? "" : args.compression;
  o.duration_s = args.duration_s;
  // before the readers exist: a Ctrl-C as soon as a writer sees them matched still closes the
  // capture with what was acknowledged (Run drains after the stop)
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  auto recorder = dds::Recorder::Open(o);
  if (!recorder.ok()) return Fail("record", recorder.status(), 2);
  std::printf("record: %zu topics on domain %d, partition '%s' -> %s\n", (*recorder)->channels(),
              o.participant.domain_id, o.participant.partition.c_str(), args.out.c_str());
  std::fflush(stdout);
  if (Status s = (*recorder)->Run(&stop_recording); !s.ok()) return Fail("record", s);
  std::printf("record: %llu messages written to %s",
              static_cast<unsigned long long>((*recorder)->messages()), args.out.c_str());
  if (const int restarts = (*recorder)->discovery_restarts(); restarts > 0) {
    std::printf(
        " (%d new participant(s) after a stalled discovery; %llu samples received twice, "
        "recorded once)",
        restarts, static_cast<unsigned long long>((*recorder)->repeated()));
  }
  std::printf("\n");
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
  AddReachOptions(cmd, &args->dds, "recorder");
  cmd->add_option("--duration", args->duration_s, "stop after this many seconds (0: on Ctrl-C)");
  cmd->add_option("--compression", args->compression,
                  "chunk compression: zstd (smaller), lz4 (faster) or none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  cmd->callback([args] { ExitCode() = Record(*args); });
}

}  // namespace clrvis::cli
