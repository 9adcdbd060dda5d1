// Between real processes over the project's Fast DDS profile (shared memory on one machine):
//   frames:  LabelFrame throughput, 30 KB frames, reliable keep-all (the actors -> embedder path);
//            the reader process counts what arrives: every frame must (goal >= 10k frames/s).
//   weights: PolicyWeights broadcast latency to 4 actor processes: from write() until the last
//            of the four has taken it (the send time travels in the message; one machine, one
//            monotonic clock), for a Reacher-sized policy (5k parameters) and a 300k one; and,
//            apart, until all four acknowledged it (reliable protocol round trip).
// Each is measured `--runs` times; medians are reported. With --security, every measure is
// taken both without and with DDS Security (a keystore made for the bench by
// `clrvis security init`'s code: authentication, data encrypted, RTPS messages signed),
// interleaved run by run, and the ratio of the medians is reported.
//   dds_bench [--runs 5] [--frames 20000] [--broadcasts 200] [--security]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/child_process.h"
#include "core/dds/endpoint.h"
#include "deploy/security/keystore.h"

namespace clrvis {
namespace {

using Clock = std::chrono::steady_clock;

// The keystore of the secure measures ("" for the plain ones): the process's, or a reader's
// from its command line.
std::string keystore;

dds::ParticipantOptions Options(int domain, const std::string& partition, const char* name,
                                const char* identity) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.partition = partition;
  o.name = name;
  o.keystore = keystore;
  o.identity = identity;
  return o;
}

// A reader's argv: this program, the role flag, then the keystore ("-": none) and `args`.
std::vector<std::string> ReaderArgv(const char* flag, std::vector<std::string> args) {
  std::vector<std::string> argv = {SelfExecutable(), flag, keystore.empty() ? "-" : keystore};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// a reader process of this program (core/child_process.h)
ChildProcess Spawn(const std::vector<std::string>& argv) {
  ChildOptions o;
  o.argv = argv;
  return std::move(ChildProcess::Start(o)).value();
}

int WaitChild(ChildProcess* child) { return child->Wait(std::chrono::hours(1)).value_or(-1); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// reader side of the frames benchmark: takes `count` frames, exits 0 if all arrived in order
int FrameReader(int domain, const std::string& partition, int count) {
  auto p =
      std::move(dds::Participant::Create(Options(domain, partition, "frame-reader", "embedder")))
          .value();
  auto reader = std::move(dds::Reader<msg::LabelFrame>::Create(p.get())).value();
  msg::LabelFrame f;
  for (int k = 0; k < count; ++k) {
    if (!reader->TakeWithin(std::chrono::seconds(30), &f).ok()) {
      std::fprintf(stderr, "frame reader: frame %d never came\n", k);
      return 1;
    }
    if (f.state_id() != static_cast<uint64_t>(k)) {
      std::fprintf(stderr, "frame reader: frame %llu where %d was due\n",
                   static_cast<unsigned long long>(f.state_id()), k);
      return 1;
    }
  }
  return 0;
}

double NowNs() {
  return static_cast<double>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
          .count());
}

// reader side of the weights benchmark: takes weights until version 0, writes "version
// latency_us" lines to `out`
int WeightsReader(int domain, const std::string& partition, const std::string& out) {
  auto p =
      std::move(dds::Participant::Create(Options(domain, partition, "actor", "actor"))).value();
  auto reader = std::move(dds::Reader<msg::PolicyWeights>::Create(p.get())).value();
  msg::PolicyWeights w;
  FILE* f = std::fopen(out.c_str(), "w");
  if (f == nullptr) return 1;
  for (;;) {
    if (!reader->TakeWithin(std::chrono::seconds(60), &w).ok()) break;
    if (w.version() == 0) break;  // the end
    std::fprintf(f, "%llu %.1f\n", static_cast<unsigned long long>(w.version()),
                 (NowNs() - w.obs_norm().count()) / 1000.0);
  }
  std::fclose(f);
  return 0;
}

double FramesRun(int domain, const std::string& partition, int count) {
  auto p = std::move(dds::Participant::Create(Options(domain, partition, "frame-writer", "actor")))
               .value();
  auto writer = std::move(dds::Writer<msg::LabelFrame>::Create(p.get())).value();
  ChildProcess child = Spawn(
      ReaderArgv("--frame-reader", {std::to_string(domain), partition, std::to_string(count)}));
  if (!writer->WaitForReaders(1, std::chrono::seconds(30)).ok()) return -1;
  msg::LabelFrame f;
  f.round(1);
  f.actor_id("actor-0");
  f.state(std::vector<float>(11, 0.5f));
  f.width(100);
  f.height(100);
  std::mt19937 rng(1);
  std::vector<uint8_t> png(30000);
  for (auto& b : png) b = static_cast<uint8_t>(rng());
  f.image_png(png);
  const auto start = Clock::now();
  for (int k = 0; k < count; ++k) {
    f.state_id(static_cast<uint64_t>(k));
    if (!writer->Write(f).ok()) {
      std::fprintf(stderr, "frames: write %d failed\n", k);
      return -1;
    }
  }
  if (writer->write_retries() > 0) {  // Fast DDS gave up early on a write (Writer::Write)
    std::printf("frames: %llu write(s) refused early and tried again\n",
                static_cast<unsigned long long>(writer->write_retries()));
  }
  const int status = WaitChild(&child);  // the reader has all of them (or failed)
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return status == 0 ? count / seconds : -1;
}

struct Broadcast {
  std::vector<double> delivered_us;  // per broadcast: until the last reader took it
  std::vector<double> acked_us;      // per broadcast: until all readers acknowledged it
  int matched = 0;                   // readers matched before the first broadcast
};

Broadcast WeightsRun(int domain, const std::string& partition, size_t params, int broadcasts) {
  auto p =
      std::move(dds::Participant::Create(Options(domain, partition, "learner", "learner"))).value();
  auto writer = std::move(dds::Writer<msg::PolicyWeights>::Create(p.get())).value();
  std::vector<ChildProcess> children;
  std::vector<std::string> files;
  for (int k = 0; k < 4; ++k) {
    files.push_back("/tmp/dds_bench_" + std::to_string(getpid()) + "_" + std::to_string(k));
    children.push_back(
        Spawn(ReaderArgv("--weights-reader", {std::to_string(domain), partition, files.back()})));
  }
  Broadcast b;
  const bool all = writer->WaitForReaders(4, std::chrono::seconds(30)).ok();
  b.matched = writer->Matched();
  if (!all) {
    for (ChildProcess& c : children) c.Signal(SIGKILL);
    for (ChildProcess& c : children) WaitChild(&c);
    for (const auto& file : files) std::remove(file.c_str());
    return b;
  }
  msg::PolicyWeights w;
  w.env("reacher");
  w.params(std::vector<float>(params, 0.25f));
  for (int k = 1; k <= broadcasts; ++k) {
    w.version(static_cast<uint64_t>(k));
    const auto start = Clock::now();
    w.obs_norm().count(NowNs());
    if (!writer->Write(w).ok() || !writer->WaitForAcknowledgments(std::chrono::seconds(10)).ok()) {
      std::fprintf(stderr, "weights: broadcast %d not acknowledged\n", k);
      break;
    }
    b.acked_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  w.version(0);
  (void)writer->Write(w);
  for (ChildProcess& c : children) WaitChild(&c);
  std::vector<double> last(static_cast<size_t>(broadcasts) + 1, -1.0);
  std::vector<int> seen(static_cast<size_t>(broadcasts) + 1, 0);
  for (const auto& file : files) {
    FILE* f = std::fopen(file.c_str(), "r");
    unsigned long long version = 0;
    double us = 0;
    while (f != nullptr && std::fscanf(f, "%llu %lf", &version, &us) == 2) {
      if (version >= 1 && version < last.size()) {
        last[version] = std::max(last[version], us);
        ++seen[version];
      }
    }
    if (f != nullptr) std::fclose(f);
    std::remove(file.c_str());
  }
  for (size_t v = 1; v < last.size(); ++v) {
    if (seen[v] == 4) b.delivered_us.push_back(last[v]);  // keep-last 1: a reader may skip one
  }
  return b;
}

}  // namespace
}  // namespace clrvis

struct Measures {
  std::vector<double> rates;  // frames/s per run
  // per parameter count: per run, the median delivery, its p99 and the median acknowledgement
  std::vector<double> delivered[2], delivered99[2], acked[2];
  int stalled_starts = 0;  // weights runs whose readers did not all match (made again)
};

constexpr size_t kParams[2] = {5000, 300000};

// One run of every measure into *m; false if one failed. `tag` keeps the runs apart.
bool MeasureOnce(int domain, const std::string& tag, int r, int frames, int broadcasts,
                 Measures* m) {
  const double rate = clrvis::FramesRun(domain, "bench-frames-" + tag + std::to_string(r), frames);
  if (rate < 0) {
    std::fprintf(stderr, "frames run %d%s failed (frames lost or late)\n", r, tag.c_str());
    return false;
  }
  m->rates.push_back(rate);
  std::printf("frames run %d%s: %d x 30 KB frames, all received in order: %.0f frames/s\n", r,
              tag.c_str(), frames, rate);
  for (int k = 0; k < 2; ++k) {
    clrvis::Broadcast b = clrvis::WeightsRun(domain, "bench-weights-" + tag + std::to_string(r),
                                             kParams[k], broadcasts);
    if (b.matched < 4) {
      // Fast DDS 2.9.1 now and then leaves a pair of endpoints unmatched when secure
      // participants start together (the stall the nodes' peer watch recovers from): the
      // measure is made again with new participants, and the stall is said and counted
      ++m->stalled_starts;
      std::fprintf(stderr,
                   "weights run %d%s: %d of 4 readers matched in 30 s (a discovery stall): made "
                   "again with new participants\n",
                   r, tag.c_str(), b.matched);
      b = clrvis::WeightsRun(domain, "bench-weights-" + tag + std::to_string(r) + "-again",
                             kParams[k], broadcasts);
    }
    if (b.acked_us.size() != static_cast<size_t>(broadcasts) || b.delivered_us.empty()) {
      std::fprintf(stderr, "weights run %d%s failed\n", r, tag.c_str());
      return false;
    }
    std::sort(b.delivered_us.begin(), b.delivered_us.end());
    m->delivered[k].push_back(clrvis::Median(b.delivered_us));
    m->delivered99[k].push_back(b.delivered_us[b.delivered_us.size() * 99 / 100]);
    m->acked[k].push_back(clrvis::Median(b.acked_us));
  }
  std::fflush(stdout);
  return true;
}

void Report(const char* what, const Measures& m, int runs, int broadcasts) {
  using clrvis::Median;
  std::printf("%s: LabelFrame throughput, median of %d: %.0f frames/s\n", what, runs,
              Median(m.rates));
  for (int k = 0; k < 2; ++k) {
    std::printf(
        "%s: PolicyWeights of %zu parameters to 4 actor processes: taken by all four after "
        "median %.0f us (p99 %.0f us); acknowledged by all four after median %.0f us "
        "(medians over %d runs of %d broadcasts)\n",
        what, kParams[k], Median(m.delivered[k]), Median(m.delivered99[k]), Median(m.acked[k]),
        runs, broadcasts);
  }
  if (m.stalled_starts > 0) {
    std::printf("%s: %d weights run(s) made again: not every reader matched in 30 s\n", what,
                m.stalled_starts);
  }
}

int main(int argc, char** argv) {
  using namespace clrvis;
  if (argc >= 6 && std::strcmp(argv[1], "--frame-reader") == 0) {
    if (std::strcmp(argv[2], "-") != 0) keystore = argv[2];
    return FrameReader(std::atoi(argv[3]), argv[4], std::atoi(argv[5]));
  }
  if (argc >= 6 && std::strcmp(argv[1], "--weights-reader") == 0) {
    if (std::strcmp(argv[2], "-") != 0) keystore = argv[2];
    return WeightsReader(std::atoi(argv[3]), argv[4], argv[5]);
  }
  int runs = 5, frames = 20000, broadcasts = 200;
  bool security = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--security") {
      security = true;
    } else if (flag == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (flag == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (flag == "--broadcasts" && i + 1 < argc) {
      broadcasts = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: dds_bench [--runs N] [--frames N] [--broadcasts N] [--security]\n");
      return 2;
    }
  }
  const int domain = 100 + static_cast<int>(getpid() % 100);
  const std::string keys = "/tmp/dds_bench_keys_" + std::to_string(getpid());
  if (security) {
    if (Status s = cli::InitKeystore(cli::KeystoreAt(keys)).status(); !s.ok()) {
      std::fprintf(stderr, "dds_bench: %s\n", s.ToString().c_str());
      return 1;
    }
  }
  Measures plain, secure;
  bool ok = true;
  for (int r = 0; r < runs && ok; ++r) {
    keystore.clear();
    ok = MeasureOnce(domain, "", r, frames, broadcasts, &plain);
    if (ok && security) {
      keystore = keys;
      ok = MeasureOnce(domain, "-secure", r, frames, broadcasts, &secure);
    }
  }
  if (security) std::system(("rm -rf " + keys).c_str());
  if (!ok) return 1;
  Report("without security", plain, runs, broadcasts);
  if (security) {
    Report("with DDS Security", secure, runs, broadcasts);
    std::printf("with/without: frames/s %.2f; delivery of 5k %.2f, of 300k %.2f\n",
                Median(secure.rates) / Median(plain.rates),
                Median(secure.delivered[0]) / Median(plain.delivered[0]),
                Median(secure.delivered[1]) / Median(plain.delivered[1]));
  }
  return 0;
}
