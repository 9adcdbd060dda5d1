// clrvis: one binary for every role and tool of the project. `clrvis --help` lists the
// subcommands that exist; each has its own --help.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "core/build_info.h"
#include "core/crash_report.h"
#include "deploy/cli/cli.h"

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

namespace {

// Levenshtein distance of two short words.
size_t Distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The first word of argv that should name a subcommand and names none, with the command it
// was given to ("clrvis", "clrvis security"): CLI11 takes it for a stray argument (exit 2 with
// no hint) or, with --help after it, prints the parent's help and exits 0. Words are checked
// level by level while the command they follow has subcommands and takes no positional
// argument; an option ends the check (CLI11 reports its errors itself).
bool UnknownCommand(CLI::App* app, int argc, char** argv) {
  std::string path = "clrvis";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return false;
    const std::vector<CLI::App*> subs = app->get_subcommands([](CLI::App*) { return true; });
    if (subs.empty() ||
        !app->get_options([](CLI::Option* o) { return o->get_positional(); }).empty()) {
      return false;
    }
    const auto named =
        std::find_if(subs.begin(), subs.end(), [&](CLI::App* s) { return s->check_name(word); });
    if (named != subs.end()) {
      app = *named;
      path += " " + word;
      continue;
    }
    // the nearest names: within a third of the word's length in edits, or sharing its start
    std::vector<std::pair<size_t, std::string>> near;
    for (CLI::App* s : subs) {
      const std::string& name = s->get_name();
      const size_t d = Distance(word, name);
      if (d <= std::max<size_t>(2, word.size() / 3) || name.rfind(word, 0) == 0) {
        near.emplace_back(d, name);
      }
    }
    std::sort(near.begin(), near.end());
    std::cerr << path << ": '" << word << "' is not a command";
    for (size_t k = 0; k < near.size() && k < 3; ++k) {
      std::cerr << (k == 0 ? "; the nearest: " : ", ") << near[k].second;
    }
    std::cerr << " (" << path << " --help lists them)\n";
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  clrvis::InstallCrashReport();  // a crash leaves its stack in the node's log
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
  clrvis::cli::AddStatusCommand(&app);
  clrvis::cli::AddTablesCommand(&app);
  if (UnknownCommand(&app, argc, argv)) return 2;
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
