#include "embedder/embedder_config.h"

#include "core/yaml_fields.h"

namespace clrvis {

Status EmbedderConfig::Validate(const std::string& file) const {
  CLRVIS_RETURN_IF_ERROR(map.encoder.Validate(file, 100));
  CLRVIS_RETURN_IF_ERROR(map.tsne.Validate(file, 0));
  if (map.pca_dim < 2) return FieldError(file, "embedder.pca_dim", "at least 2");
  if (!(round_timeout_s >= 0)) {
    return FieldError(file, "embedder.round_timeout_s", "seconds >= 0 (0: none)");
  }
  if (min_frames <= 3 * map.tsne.perplexity) {
    return FieldError(file, "embedder.min_frames",
                      "more than 3 x tsne.perplexity frames, got " + std::to_string(min_frames));
  }
  if (threads < 0 || threads > 1024) {
    return FieldError(file, "embedder.threads", "0 (one per core) or a count up to 1024");
  }
  return Status::Ok();
}

void ReadFields(YamlFields* f, EmbedderConfig* out) {
  ReadSection(f, "encoder", &out->map.encoder);
  ReadSection(f, "tsne", &out->map.tsne);
  f->Read("pca_dim", &out->map.pca_dim);
  f->Read("fresh_encoder", &out->map.fresh_encoder);
  // both (the paper), contrastive (the image encoder alone) or reward (the reward model's
  // embedding alone): the ablations of the joint embedding
  enum class Blocks { kBoth, kContrastive, kReward };
  Blocks blocks = !out->map.use_reward        ? Blocks::kContrastive
                  : !out->map.use_contrastive ? Blocks::kReward
                                              : Blocks::kBoth;
  f->Read("blocks", &blocks,
          {{"both", Blocks::kBoth},
           {"contrastive", Blocks::kContrastive},
           {"reward", Blocks::kReward}});
  out->map.use_contrastive = blocks != Blocks::kReward;
  out->map.use_reward = blocks != Blocks::kContrastive;
  f->Read("round_timeout_s", &out->round_timeout_s);
  f->Read("min_frames", &out->min_frames);
  f->Read("threads", &out->threads);
}

}  // namespace clrvis
