#include "embedder/embedder_checkpoint.h"

#include "core/binary_io.h"
#include "core/files.h"

namespace clrvis {
namespace {

constexpr uint64_t kMagic = 0x54504b4344424d45ull;  // "EMBDCKPT"
constexpr uint64_t kFormat = 1;

}  // namespace

Status SaveEmbedderCheckpoint(const std::string& path, const MapBuilder& builder,
                              const StateMap& map) {
  BinaryWriter w;
  w.U64(kMagic);
  w.U64(kFormat);
  w.U64(map.round);
  w.U64(map.reward_model_version);
  w.U64(map.state_ids.size());
  for (uint64_t id : map.state_ids) w.U64(id);
  w.F32Vec(map.xy);
  builder.SaveTo(&w);
  return w.CommitTo(path);
}

StatusOr<std::optional<StateMap>> LoadEmbedderCheckpoint(const std::string& path,
                                                         MapBuilder* builder) {
  if (!PathExists(path)) return std::optional<StateMap>();
  CLRVIS_ASSIGN_OR_RETURN(BinaryReader r, BinaryReader::FromFile(path));
  if (r.U64() != kMagic || r.U64() != kFormat) {
    return InvalidArgument("'" + path + "' is not an embedder checkpoint of this version");
  }
  StateMap map;
  map.round = static_cast<uint32_t>(r.U64());
  map.reward_model_version = r.U64();
  const uint64_t n = r.U64();
  if (r.status().ok() && n > (uint64_t{1} << 24)) r.Fail("implausible number of states");
  for (uint64_t k = 0; r.status().ok() && k < n; ++k) map.state_ids.push_back(r.U64());
  map.xy = r.F32s();
  if (!r.status().ok()) return r.status();
  // no coordinates: a map of states only (a DRLHP run's: its labeler needs no positions)
  if (!map.xy.empty() && map.xy.size() != 2 * map.state_ids.size()) {
    return InvalidArgument("'" + path + "' holds " + std::to_string(map.xy.size()) +
                           " coordinates for " + std::to_string(map.state_ids.size()) + " states");
  }
  if (Status s = builder->LoadFrom(&r); !s.ok()) {
    return Status(s.code(), "'" + path + "': " + s.message());
  }
  if (!r.at_end()) return InvalidArgument("'" + path + "' has trailing bytes");
  return std::optional<StateMap>(std::move(map));
}

}  // namespace clrvis
