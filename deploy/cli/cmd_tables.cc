// `clrvis tables [DIR...] [--readme FILE [--check] [--quotes-in TEXT...]]`: the tables of the
// experiments' results (deploy/experiment/results_tables.h) as Markdown on stdout; with --readme,
// written into FILE between its markers (the folders those name, beside FILE, unless DIRs are
// given), or with --check only compared: exit 1, naming the first line that differs, when FILE
// is not what its data make. Either way exit 1, naming each, when FILE's prose (or a --quotes-in
// TEXT) quotes a number no generated table holds (deploy/experiment/quoted_numbers.h).
#include <cstdio>

#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/experiment/quoted_numbers.h"
#include "deploy/experiment/results_tables.h"

namespace clrvis::cli {
namespace {

struct TablesArgs {
  std::vector<std::string> dirs;
  std::string readme;
  std::vector<std::string> quotes_in;  // texts whose quotes the README's tables must hold
  bool check = false;
};

std::string FolderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// the 1-based number of the first line where a and b differ
size_t FirstDifferentLine(const std::string& a, const std::string& b) {
  size_t line = 1;
  for (size_t i = 0; i < a.size() && i < b.size() && a[i] == b[i]; ++i) line += a[i] == '\n';
  return line;
}

int Tables(const TablesArgs& args) {
  if ((args.check || !args.quotes_in.empty()) && args.readme.empty()) {
    return Fail("tables", InvalidArgument("--check and --quotes-in need a --readme FILE"), 2);
  }
  std::string text;
  std::vector<std::string> dirs = args.dirs;
  if (!args.readme.empty()) {
    auto read = ReadFileUpTo(args.readme, 16 << 20);
    if (!read.ok()) return Fail("tables", read.status(), 2);
    text = *read;
    if (dirs.empty()) {
      auto folders = TablesFolders(text);
      if (!folders.ok()) {
        return Fail("tables", InvalidArgument(args.readme + ": " + folders.status().message()), 2);
      }
      for (const std::string& f : *folders) dirs.push_back(FolderOf(args.readme) + "/" + f);
    }
  }
  if (dirs.empty()) return Fail("tables", InvalidArgument("no experiment folder given"), 2);
  std::vector<ExperimentData> experiments;
  std::vector<HumanTimeData> human_time;
  for (const std::string& dir : dirs) {
    if (IsHumanTimeFolder(dir)) {
      auto data = ReadHumanTimeData(dir);
      if (!data.ok()) return Fail("tables", data.status(), 2);
      human_time.push_back(std::move(*data));
      continue;
    }
    auto data = ReadExperimentData(dir);
    if (!data.ok()) return Fail("tables", data.status(), 2);
    experiments.push_back(std::move(*data));
  }
  const std::string tables = ResultsTables(experiments, human_time);
  if (args.readme.empty()) {
    std::fputs(tables.c_str(), stdout);
    return 0;
  }
  auto updated = ReplaceTablesBlock(text, tables);
  if (!updated.ok()) {
    return Fail("tables", InvalidArgument(args.readme + ": " + updated.status().message()), 2);
  }
  // the prose's quotes (the README's and those of --quotes-in), of the tables as the data make
  // them
  std::vector<std::pair<std::string, std::vector<UnquotedNumber>>> unquoted;
  auto found = UnquotedNumbers(*updated);
  if (!found.ok()) {
    return Fail("tables", InvalidArgument(args.readme + ": " + found.status().message()), 2);
  }
  unquoted.emplace_back(args.readme, std::move(*found));
  for (const std::string& file : args.quotes_in) {
    auto other = ReadFileUpTo(file, 16 << 20);
    if (!other.ok()) return Fail("tables", other.status(), 2);
    auto in = UnquotedNumbersAgainst(*other, *updated);
    if (!in.ok()) return Fail("tables", InvalidArgument(file + ": " + in.status().message()), 2);
    unquoted.emplace_back(file, std::move(*in));
  }
  auto quotes_ok = [&] {
    bool ok = true;
    for (const auto& [file, numbers] : unquoted) {
      for (const UnquotedNumber& u : numbers) {
        std::fprintf(stderr, "tables: %s:%zu: '%s' is in no generated table of %s\n", file.c_str(),
                     u.line, u.text.c_str(), args.readme.c_str());
      }
      if (!numbers.empty()) {
        std::fprintf(stderr,
                     "tables: %s: %zu number(s) of the prose quote no table (correct them, or "
                     "mark where they come from: <!-- clrvis unchecked: FROM --> ... <!-- "
                     "/clrvis unchecked -->)\n",
                     file.c_str(), numbers.size());
      }
      ok = ok && numbers.empty();
    }
    return ok;
  };
  if (args.check) {
    if (*updated == text) {
      if (!quotes_ok()) return 1;
      std::printf("tables: %s matches its %zu experiments' data\n", args.readme.c_str(),
                  experiments.size());
      return 0;
    }
    std::fprintf(stderr,
                 "tables: %s:%zu: the tables are not what the data make (run `clrvis tables "
                 "--readme %s` to write them)\n",
                 args.readme.c_str(), FirstDifferentLine(text, *updated), args.readme.c_str());
    return 1;
  }
  if (Status s = ReplaceFile(args.readme, *updated); !s.ok()) return Fail("tables", s, 2);
  std::printf("tables: %s written from %zu experiments\n", args.readme.c_str(), experiments.size());
  return quotes_ok() ? 0 : 1;
}

}  // namespace

void AddTablesCommand(CLI::App* app) {
  auto args = std::make_shared<TablesArgs>();
  auto* cmd = app->add_subcommand(
      "tables",
      "The results' tables (H1, speed-ups, ablations, noise, break-even, final returns) from "
      "experiment folders' CSVs, as Markdown, or into a README between its markers");
  cmd->add_option("dirs", args->dirs, "experiment folders (each with its results.csv)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--readme", args->readme,
                  "write the tables into FILE between '<!-- clrvis tables: FOLDER... -->' and "
                  "'<!-- /clrvis tables -->' (the folders it names, beside FILE)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--quotes-in", args->quotes_in,
                  "with --readme: also hold these texts' quotes (mean ± s.e., intervals, p = X) "
                  "to the README's tables")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--check", args->check,
                "with --readme: write nothing; exit 1 if FILE's tables are not its data's");
  cmd->callback([args] { ExitCode() = Tables(*args); });
}

}  // namespace clrvis::cli
