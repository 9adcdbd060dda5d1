// `clrvis capture info FILE.mcap [--verify]`: what a capture holds — its channels (topic,
// schema, encoding, QoS, message count), message count and time span, chunks, whether it has its
// summary or was cut short. From the summary when the file has one (the data is not read: a
// multi-GB capture answers at once); --verify then reads every chunk (sizes, CRCs).
#include <cstdio>
#include <map>

#include "core/mcap/mcap.h"
#include "deploy/cli/cli.h"

namespace clrvis::cli {
namespace {

int RunInfo(const std::string& file, bool verify) {
  auto reader = mcap::McapReader::Open(file);
  if (!reader.ok()) return Fail("capture info", reader.status(), 2);
  const mcap::McapReader& r = **reader;
  uint64_t verified = 0;
  if (verify) {
    const Status read = (*reader)->ReadMessages([&](const mcap::Message&) {
      ++verified;
      return true;
    });
    if (!read.ok()) return Fail("capture info", read, 2);
  }
  const mcap::Statistics& s = r.statistics();
  const double span = s.message_count > 0 ? (s.message_end_time - s.message_start_time) / 1e9 : 0;
  std::printf("%s: %llu messages in %u chunks over %.3f s%s\n", file.c_str(),
              static_cast<unsigned long long>(s.message_count), s.chunk_count, span,
              r.has_summary() ? " (from its summary)" : " (no summary: counted)");
  if (verify) {
    std::printf("  verified: %llu messages read, every chunk's size and CRC checked%s\n",
                static_cast<unsigned long long>(verified),
                verified == s.message_count ? "" : " (NOT the count above)");
  }
  if (!r.truncation().empty()) std::printf("  cut short: %s\n", r.truncation().c_str());
  std::printf("  %-28s %-30s %-8s %-12s %10s\n", "topic", "type", "encoding", "qos", "messages");
  for (const auto& [id, c] : r.channels()) {
    const auto schema = r.schemas().find(c.schema_id);
    const auto qos = c.metadata.find("qos");
    const auto count = s.channel_message_counts.find(id);
    std::printf("  %-28s %-30s %-8s %-12s %10llu\n", c.topic.c_str(),
                schema == r.schemas().end() ? "?" : schema->second.name.c_str(),
                c.message_encoding.c_str(), qos == c.metadata.end() ? "" : qos->second.c_str(),
                static_cast<unsigned long long>(
                    count == s.channel_message_counts.end() ? 0 : count->second));
  }
  return 0;
}

}  // namespace

void AddCaptureCommand(CLI::App* app) {
  auto* capture = app->add_subcommand("capture", "Topic captures (MCAP files)");
  capture->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto* info = capture->add_subcommand(
      "info", "Topics, message counts, time span and types of a capture; says if it was cut short");
  info->add_option("file", *file, "the capture (.mcap)")->required()->check(CLI::ExistingFile);
  auto verify = std::make_shared<bool>(false);
  info->add_flag("--verify", *verify, "read every chunk and check its size and CRC");
  info->callback([file, verify] { ExitCode() = RunInfo(*file, *verify); });
}

}  // namespace clrvis::cli
