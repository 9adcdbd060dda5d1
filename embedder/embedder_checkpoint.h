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

#include "core/state_map.h"
#include "core/status.h"
#include "embedder/map_builder.h"

namespace clrvis {

Status SaveEmbedderCheckpoint(const std::string& path, const MapBuilder& builder,
                              const StateMap& map);
// The last map, with the builder restored; nothing (and the builder untouched) if there is no
// file at `path`. After an error the builder may be half restored: do not build with it.
StatusOr<std::optional<StateMap>> LoadEmbedderCheckpoint(const std::string& path,
                                                         MapBuilder* builder);

}  // namespace clrvis
