// libFuzzer target for the checkpoints a resumed run reads (a damaged disk, or a file put in a
// run folder): the input's first byte picks the learner's (RUN/learner.ckpt) or the embedder's
// (RUN/embedder.ckpt); the rest is the checkpoint's content, which this target seals with its
// checksum (core/binary_io.h) so that mutations reach the parsers, not only the checksum. The
// learner's is resumed as `clrvis run --resume` does (ClrvisLoop::Create in a run folder that
// holds it; if it loads, the loop starts and ticks on it); the embedder's is loaded into a map
// builder as a restarted embedder does. A crash, a sanitizer report, an exception, a leak or a
// timeout is a finding; a refused checkpoint is the expected answer.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/clock.h"
#include "core/crc32.h"
#include "embedder/embedder_checkpoint.h"
#include "tests/fuzz/fuzz_run.h"

namespace {

// the content, then its CRC-32 and the tag, as BinaryWriter::CommitTo ends a file
void WriteSealed(const std::string& path, const uint8_t* data, size_t size) {
  const uint32_t crc = clrvis::Crc32(data, size);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.write(reinterpret_cast<const char*>(&crc), sizeof(crc));
  out.write("CLRVCRC1", 8);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace clrvis;
  using namespace clrvis::fuzz;
  static FILE* const quiet = std::freopen("/dev/null", "w", stdout);  // the loop's progress
  (void)quiet;
  static const std::string base = [] {
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp != nullptr ? tmp : "/tmp") + "/checkpoint_fuzz." +
           std::to_string(getpid());
  }();
  if (size < 1) return 0;
  FreshFolder(base);
  if (data[0] % kCheckpoints == kLearnerCheckpoint) {
    WriteSealed(base + "/learner.ckpt", data + 1, size - 1);
    LoopOptions options = RunOptions(base);
    options.resume = true;
    ManualClock clock;
    NoOutputs outputs;
    StatusOr<std::unique_ptr<ClrvisLoop>> loop = ClrvisLoop::Create(options, &clock, &outputs);
    if (!loop.ok()) return 0;  // refused, with the reason
    (*loop)->OnActorStatus("actor-0");
    if (!(*loop)->Start().ok()) return 0;
    for (int k = 0; k < 3; ++k) {
      clock.Advance(0.05);
      if (!(*loop)->Tick().ok()) return 0;
    }
  } else {
    WriteSealed(base + "/embedder.ckpt", data + 1, size - 1);
    MapBuilder builder(kImageSize, EmbedderMapConfig(), 7);
    (void)LoadEmbedderCheckpoint(base + "/embedder.ckpt", &builder);
  }
  return 0;
}
