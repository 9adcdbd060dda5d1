// EmbedderConfig: the `embedder` section of a run config: the map (encoder, t-SNE, PCA) and
// how a round is collected.
#pragma once

#include "embedder/map_builder.h"

namespace clrvis {

struct EmbedderConfig {
  MapConfig map;
  double round_timeout_s = 120.0;  // after the round opens, build with what arrived
  int min_frames = 100;            // ... if at least this many frames did
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, EmbedderConfig* out);

}  // namespace clrvis
