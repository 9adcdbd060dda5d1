// MCAP captures at scale: writes a capture of --gib GiB (LabelFrame-sized messages of
// incompressible bytes, --compression chunks), then reads every message of it, --runs times,
// each read in a child process of its own so that its peak RSS (getrusage) is its own:
//   streaming   McapReader::Open (pread, one chunk at a time) + ReadMessages
//   in memory   the baseline: the whole file read into memory first (FromBytes), as the reader
//               did before issue 21
//   info        McapReader::Open alone (the summary: what `clrvis capture info` reads)
// Prints the medians: seconds, MB/s, peak RSS. Results: bench/RESULTS.md.
//   build/release/bench/mcap_bench [--gib 2] [--runs 3] [--compression lz4] [--dir /tmp]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/mcap/mcap.h"

namespace {

using Clock = std::chrono::steady_clock;
using clrvis::mcap::McapReader;

struct Measured {
  double seconds = 0;
  double rss_mb = 0;
  uint64_t messages = 0;
};

// Runs `work` in a child; its wall time, peak RSS and the count it reports (through a pipe).
Measured InChild(const std::function<uint64_t()>& work) {
  int fds[2];
  if (pipe(fds) != 0) std::abort();
  const auto start = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const uint64_t n = work();
    if (write(fds[1], &n, sizeof(n)) != sizeof(n)) _exit(2);
    _exit(0);
  }
  close(fds[1]);
  Measured m;
  if (read(fds[0], &m.messages, sizeof(m.messages)) != sizeof(m.messages)) m.messages = 0;
  close(fds[0]);
  int status = 0;
  struct rusage usage;
  wait4(pid, &status, 0, &usage);
  m.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  m.rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // kilobytes
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) m.messages = 0;
  return m;
}

uint64_t ReadAll(McapReader* reader) {
  uint64_t n = 0;
  const clrvis::Status s = reader->ReadMessages([&](const clrvis::mcap::Message& m) {
    n += m.data.empty() ? 0 : 1;
    return true;
  });
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.ToString().c_str());
    return 0;
  }
  return n;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  double gib = 2;
  int runs = 3;
  std::string compression = "lz4", dir = "/tmp";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--gib")) gib = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--compression")) compression = argv[i + 1];
    if (!std::strcmp(argv[i], "--dir")) dir = argv[i + 1];
  }
  const std::string path = dir + "/mcap_bench_" + std::to_string(getpid()) + ".mcap";
  // the capture: 30 KB messages (a LabelFrame's PNG and state), bytes from a random pool
  const size_t message_bytes = 30000;
  const uint64_t total = static_cast<uint64_t>(gib * (1ull << 30));
  std::string pool(64u << 20, '\0');
  std::mt19937_64 rng(1);
  for (size_t i = 0; i + 8 <= pool.size(); i += 8) {
    const uint64_t r = rng();
    std::memcpy(pool.data() + i, &r, 8);
  }
  auto start = Clock::now();
  uint64_t written = 0;
  {
    clrvis::mcap::WriterOptions o;
    o.compression = compression == "none" ? "" : compression;
    auto w = std::move(clrvis::mcap::McapWriter::Open(path, o)).value();
    const uint16_t s = *w->AddSchema("clrvis::msg::LabelFrame", "omgidl", "struct LabelFrame {};");
    const uint16_t c = *w->AddChannel("clrvis/LabelFrame", s, "cdr");
    for (uint32_t k = 0; written < total; ++k) {
      clrvis::mcap::Message m;
      m.channel_id = c;
      m.sequence = k;
      m.log_time = m.publish_time = 1700000000000000000ull + k * 1000ull;
      const size_t at = (static_cast<size_t>(k) * 7919 * 64) % (pool.size() - message_bytes);
      m.data.assign(pool, at, message_bytes);
      if (!w->Write(m).ok()) return 1;
      written += message_bytes;
    }
    if (!w->Close().ok()) return 1;
  }
  pool.clear();
  pool.shrink_to_fit();
  std::ifstream size_of(path, std::ios::binary | std::ios::ate);
  const double file_mb = static_cast<double>(size_of.tellg()) / (1 << 20);
  std::printf("mcap_bench: %.0f MB capture (%s chunks) written in %.1f s: %s\n", file_mb,
              compression.c_str(), std::chrono::duration<double>(Clock::now() - start).count(),
              path.c_str());
  std::fflush(stdout);

  std::vector<double> stream_s, stream_rss, memory_s, memory_rss, info_s, info_rss;
  uint64_t expected = 0;
  bool all_read = true;
  for (int run = 0; run < runs; ++run) {
    const Measured info = InChild([&] {
      auto r = McapReader::Open(path);
      return r.ok() ? (*r)->statistics().message_count : 0;
    });
    expected = info.messages;
    const Measured streamed = InChild([&] {
      auto r = McapReader::Open(path);
      return r.ok() ? ReadAll(r->get()) : 0;
    });
    const Measured in_memory = InChild([&]() -> uint64_t {
      std::ifstream in(path, std::ios::binary);
      std::stringstream bytes;
      bytes << in.rdbuf();
      auto r = McapReader::FromBytes(bytes.str(), path);
      return r.ok() ? ReadAll(r->get()) : 0;
    });
    all_read =
        all_read && streamed.messages == expected && in_memory.messages == expected && expected > 0;
    info_s.push_back(info.seconds);
    info_rss.push_back(info.rss_mb);
    stream_s.push_back(streamed.seconds);
    stream_rss.push_back(streamed.rss_mb);
    memory_s.push_back(in_memory.seconds);
    memory_rss.push_back(in_memory.rss_mb);
    std::printf("run %d: streaming %.1f s %.0f MB, in memory %.1f s %.0f MB, info %.3f s\n", run,
                streamed.seconds, streamed.rss_mb, in_memory.seconds, in_memory.rss_mb,
                info.seconds);
    std::fflush(stdout);
  }
  std::remove(path.c_str());
  std::printf("\n%.0f MB, %llu messages, medians of %d runs%s\n", file_mb,
              static_cast<unsigned long long>(expected), runs,
              all_read ? "" : " (SOME READS FAILED)");
  std::printf("| reader | seconds | MB/s | peak RSS (MB) |\n|---|---|---|---|\n");
  std::printf("| streaming (pread, a chunk at a time) | %.2f | %.0f | %.0f |\n", Median(stream_s),
              file_mb / Median(stream_s), Median(stream_rss));
  std::printf("| whole file in memory (baseline) | %.2f | %.0f | %.0f |\n", Median(memory_s),
              file_mb / Median(memory_s), Median(memory_rss));
  std::printf("| info from the summary (Open) | %.3f | - | %.0f |\n", Median(info_s),
              Median(info_rss));
  std::printf("streaming / in memory: time %.2f, peak RSS %.3f\n",
              Median(stream_s) / Median(memory_s), Median(stream_rss) / Median(memory_rss));
  return all_read ? 0 : 1;
}
