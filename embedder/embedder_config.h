// EmbedderConfig: the `embedder` section of a run config: the map (encoder, t-SNE, PCA) and
// how a round is collected.
#pragma once

#include "embedder/map_builder.h"

namespace clrvis {

struct EmbedderConfig {
  MapConfig map;
  // 0: a round's map waits for every one of its frames (the learner sees that they come). More:
  // after this long, build with what arrived, if at least min_frames did (the run is then not
  // repeatable: which frames made it depends on timing)
  double round_timeout_s = 0;
  int min_frames = 100;
  // threads of the encoder's training and embedding (0: one per core, 1: the calling thread
  // alone); the maps are the same bits with any number (embedder/encoder.h)
  int threads = 0;
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, EmbedderConfig* out);

}  // namespace clrvis
