// Writes the checkpoint fuzzer's seed corpus (tests/fuzz/checkpoint_fuzz.cc): real checkpoints
// of its run without their seal, after the fuzzer's selector byte: the learner's at its first
// round and in training after one (a ranking fitted), the embedder's before any encoder and
// after a map was built. Usage: checkpoint_fuzz_seeds DIR
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/clock.h"
#include "core/sampling.h"
#include "embedder/embedder_checkpoint.h"
#include "tests/fuzz/fuzz_run.h"

namespace clrvis {
namespace {

constexpr size_t kSealBytes = 12;  // CRC-32 and the tag, which the fuzzer adds again

bool WriteSeed(const std::string& path, fuzz::Checkpoint kind, const std::string& checkpoint) {
  std::ifstream in(checkpoint, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string bytes = text.str();
  if (bytes.size() < kSealBytes) return false;
  std::ofstream out(path, std::ios::binary);
  out.put(static_cast<char>(kind));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() - kSealBytes));
  return static_cast<bool>(out);
}

bool LearnerSeeds(const std::string& dir, const std::string& work) {
  for (const bool trained : {false, true}) {
    fuzz::FreshFolder(work);
    ManualClock clock;
    fuzz::NoOutputs outputs;
    auto loop = ClrvisLoop::Create(fuzz::RunOptions(work), &clock, &outputs);
    if (!loop.ok()) return false;
    (*loop)->OnActorStatus("actor-0");
    if (!(*loop)->Start().ok() || !(*loop)->Tick().ok()) return false;
    if (trained) {
      std::vector<uint64_t> ids;
      for (uint32_t k = 0; k < 4; ++k) {
        LabelFrame f;
        f.state_id = StateId(0, 0, k);
        f.actor_id = "actor-0";
        f.state = std::vector<float>(11, 0.1f * static_cast<float>(k));
        f.oracle_reward = -static_cast<double>(k);
        (*loop)->OnFrame(f);
        ids.push_back(f.state_id);
      }
      ClusterRanking r;
      r.labeler_id = "simulated-0";
      r.labeler_kind = "simulated";
      r.human_seconds = 45;
      r.clusters = {{ids[3], ids[2]}, {ids[1], ids[0]}};
      (*loop)->OnRanking(r);
      clock.Advance(0.05);
      if (!(*loop)->Tick().ok()) return false;
    }
    if (!(*loop)->Stop().ok()) return false;
    const std::string name = trained ? "/learner_training.bin" : "/learner_first_round.bin";
    if (!WriteSeed(dir + name, fuzz::kLearnerCheckpoint, work + "/learner.ckpt")) return false;
  }
  return true;
}

bool EmbedderSeeds(const std::string& dir, const std::string& work) {
  fuzz::FreshFolder(work);
  const std::string path = work + "/embedder.ckpt";
  MapBuilder builder(fuzz::kImageSize, fuzz::EmbedderMapConfig(), 7);
  StateMap map;
  map.state_ids = {1, 2};
  map.xy = {0.5f, -1.f, 2.f, 3.f};
  if (!SaveEmbedderCheckpoint(path, builder, map).ok()) return false;
  if (!WriteSeed(dir + "/embedder_no_encoder.bin", fuzz::kEmbedderCheckpoint, path)) return false;
  std::vector<Image> frames;
  for (int k = 0; k < 8; ++k) {
    Image image{fuzz::kImageSize, fuzz::kImageSize,
                std::vector<uint8_t>(fuzz::kImageSize * fuzz::kImageSize * 3)};
    for (size_t i = 0; i < image.rgb.size(); ++i)
      image.rgb[i] = static_cast<uint8_t>(i * 7 + k * 31);
    frames.push_back(std::move(image));
  }
  auto built = builder.Build(0, frames, nullptr);
  if (!built.ok()) {
    std::fprintf(stderr, "checkpoint_fuzz_seeds: %s\n", built.status().ToString().c_str());
    return false;
  }
  map.state_ids.clear();
  map.xy.clear();
  for (int k = 0; k < 8; ++k) {
    map.state_ids.push_back(static_cast<uint64_t>(k));
    map.xy.push_back(static_cast<float>(built->xy(k, 0)));
    map.xy.push_back(static_cast<float>(built->xy(k, 1)));
  }
  if (!SaveEmbedderCheckpoint(path, builder, map).ok()) return false;
  return WriteSeed(dir + "/embedder_after_a_map.bin", fuzz::kEmbedderCheckpoint, path);
}

}  // namespace
}  // namespace clrvis

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: checkpoint_fuzz_seeds DIR\n"), 2;
  const std::string dir = argv[1];
  const std::string work = dir + "/.work";
  const bool ok = clrvis::LearnerSeeds(dir, work) && clrvis::EmbedderSeeds(dir, work);
  clrvis::fuzz::FreshFolder(work);
  ::rmdir(work.c_str());
  return ok ? 0 : 1;
}
