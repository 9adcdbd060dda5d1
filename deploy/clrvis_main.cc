// clrvis: one binary for every role and tool of the project. `clrvis --help` lists the
// subcommands that exist; each has its own --help.
#include <iostream>

#include "core/build_info.h"
#include "deploy/cli.h"

namespace clrvis::cli {
int& ExitCode() {
  static int code = 0;
  return code;
}

int Fail(const char* command, const Status& status, int code) {
  std::cerr << "clrvis " << command << ": " << status.ToString() << "\n";
  return code;
}
}  // namespace clrvis::cli

int main(int argc, char** argv) {
  CLI::App app{
      "CLRVis over DDS: reward learning from rankings of clusters of states on a t-SNE "
      "map, as a distributed actor/learner system over Fast DDS."};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", [] {
    const clrvis::BuildInfo b = clrvis::ThisBuild();
    return "clrvis " + b.version + " (commit " + b.commit + ", binary " + b.binary + ")\n" +
           b.Flavour();
  });
  clrvis::cli::AddEnvsCommand(&app);
  clrvis::cli::AddRenderCommand(&app);
  clrvis::cli::AddConfigCommand(&app);
  clrvis::cli::AddOracleCommand(&app);
  clrvis::cli::AddTsneCommand(&app);
  clrvis::cli::AddNodeCommands(&app);
  clrvis::cli::AddRunCommand(&app);
  clrvis::cli::AddExperimentCommand(&app);
  clrvis::cli::AddCalibrateCommand(&app);
  clrvis::cli::AddRecordCommand(&app);
  clrvis::cli::AddReplayCommand(&app);
  clrvis::cli::AddCaptureCommand(&app);
  clrvis::cli::AddBehaviourCommand(&app);
  clrvis::cli::AddHumanTimeCommand(&app);
  clrvis::cli::AddSecurityCommand(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; any usage error exits 2, as a bad config does
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    // a command's bug, not the input's fault (bad input is a Status, exit 2): one line, and an
    // exit code of its own (EX_SOFTWARE) that the broken-input tests look for
    std::cerr << "clrvis: internal error: " << e.what() << "\n";
    return 70;
  }
  if (app.get_subcommands().empty()) {  // neither a subcommand nor --version
    std::cerr << app.help() << "clrvis: give a subcommand (clrvis --help)\n";
    return 2;
  }
  return clrvis::cli::ExitCode();
}
