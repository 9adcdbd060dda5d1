// The subcommands of the `clrvis` binary. Each Add*Command registers one CLI11 subcommand
// whose callback runs it; a subcommand's result is its exit code: 0 on success, 1 on a
// runtime failure (message on stderr), 2 on bad usage or a bad config.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "core/dds/participant.h"
#include "core/status.h"

namespace clrvis::cli {

// Set by a subcommand's callback; main() returns it.
int& ExitCode();

// The options by which a tool (record, status) reaches a run's nodes: --domain, --partition,
// --peers, --discovery-server, --keystore (as `identity` of it), --insecure, --run-id,
// --loopback-only. (cli_options.cc)
void AddReachOptions(CLI::App* cmd, dds::DdsOverrides* dds, const std::string& identity);

// Prints "clrvis COMMAND: <status>" to stderr and returns `code` (the exit code to use).
int Fail(const char* command, const Status& status, int code = 1);

void AddEnvsCommand(CLI::App* app);
void AddRenderCommand(CLI::App* app);
void AddConfigCommand(CLI::App* app);
void AddOracleCommand(CLI::App* app);
void AddTsneCommand(CLI::App* app);
void AddNodeCommands(CLI::App* app);
void AddCalibrateCommand(CLI::App* app);
void AddRunCommand(CLI::App* app);
void AddExperimentCommand(CLI::App* app);
void AddCaptureCommand(CLI::App* app);
void AddRecordCommand(CLI::App* app);
void AddReplayCommand(CLI::App* app);
void AddBehaviourCommand(CLI::App* app);
void AddHumanTimeCommand(CLI::App* app);
void AddSecurityCommand(CLI::App* app);
void AddStatusCommand(CLI::App* app);
void AddTablesCommand(CLI::App* app);

// The end-behaviour figure of a finished (or checkpointed) run: one mean-action episode of the
// policy in RUN/learner.ckpt (reset with env.seed + seed) as a strip of `frames` frames of
// `size` pixels a side, written to `png`; its oracle return in *oracle_return.
// (cmd_behaviour.cc; `clrvis experiment` draws one per experiment.)
Status WriteEndBehaviour(const std::string& run_dir, const std::string& png, int frames,
                         double* oracle_return, int size = 200, uint64_t seed = 0);

}  // namespace clrvis::cli
