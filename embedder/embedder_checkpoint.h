// The embedder's checkpoint (RUN/embedder.ckpt): the map builder's encoder as the last map left
// it, and that map (its round, the reward model it joined, its state ids and coordinates),
// written before the map is published. A restarted embedder (a resumed run) goes on from it:
// asked for that round again it publishes the same map, and it builds the next rounds' maps as
// an embedder that never stopped would. Written atomically; a file that is not an embedder
// checkpoint, or of another encoder's shape, is refused with the reason.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "embedder/map_builder.h"

namespace clrvis {

struct PublishedMap {
  uint32_t round = 0;
  uint64_t reward_model_version = 0;
  std::vector<uint64_t> state_ids;
  std::vector<float> xy;  // x, y per state; empty for states without positions (DRLHP)
};

Status SaveEmbedderCheckpoint(const std::string& path, const MapBuilder& builder,
                              const PublishedMap& map);
// The last map, with the builder restored; nothing (and the builder untouched) if there is no
// file at `path`. After an error the builder may be half restored: do not build with it.
StatusOr<std::optional<PublishedMap>> LoadEmbedderCheckpoint(const std::string& path,
                                                             MapBuilder* builder);

}  // namespace clrvis
