#include "embedder/encoder.h"

#include <cmath>

#include "core/yaml_fields.h"
#include "embedder/nt_xent.h"

namespace clrvis {

Status EncoderConfig::Validate(const std::string& file, int image_size) const {
  if (crop < 8 || crop > image_size) {
    return FieldError(
        file, "encoder.crop",
        "8..image size (" + std::to_string(image_size) + "), got " + std::to_string(crop));
  }
  if (channels.empty()) return FieldError(file, "encoder.channels", "at least one layer");
  int side = crop;
  for (int c : channels) {
    if (c < 1 || c > 1024) return FieldError(file, "encoder.channels", "widths in 1..1024");
    side = (side - 3) / 2 + 1;
    if (side < 1) {
      return FieldError(file, "encoder.channels", "fewer layers: the crop shrinks to nothing");
    }
  }
  if (embedding_dim < 1) return FieldError(file, "encoder.embedding_dim", "a positive size");
  if (batch_size < 2) return FieldError(file, "encoder.batch_size", "at least 2");
  if (!(learning_rate > 0)) return FieldError(file, "encoder.learning_rate", "a positive number");
  if (!(temperature > 0)) return FieldError(file, "encoder.temperature", "a positive number");
  if (steps < 0) return FieldError(file, "encoder.steps", "a number >= 0");
  return Status::Ok();
}

void ReadFields(YamlFields* f, EncoderConfig* out) {
  f->Read("crop", &out->crop);
  f->Read("channels", &out->channels);
  f->Read("embedding_dim", &out->embedding_dim);
  f->Read("batch_size", &out->batch_size);
  f->Read("learning_rate", &out->learning_rate);
  f->Read("temperature", &out->temperature);
  f->Read("steps", &out->steps);
}

namespace {
nn::MlpSpec HeadSpec(const EncoderConfig& c) {
  int side = c.crop;
  for (size_t l = 0; l < c.channels.size(); ++l) side = (side - 3) / 2 + 1;
  return {side * side * c.channels.back(), {}, c.embedding_dim, nn::Activation::kRelu};
}
}  // namespace

ContrastiveEncoder::ContrastiveEncoder(int image_size, const EncoderConfig& config, uint64_t seed)
    : image_size_(image_size), config_(config), head_(HeadSpec(config)), adam_(1, {}) {
  int side = config.crop, in_c = 3, offset = 0;
  for (int c : config.channels) {
    ConvSpec spec{in_c, side, side, c, 3, 2};
    convs_.emplace_back(spec);
    conv_offsets_.push_back(offset);
    offset += spec.NumParams();
    side = spec.out_h();
    in_c = c;
  }
  head_offset_ = offset;
  params_.resize(offset + head_.spec().NumParams());
  grad_.resize(params_.size());
  adam_ =
      nn::Adam<float>(static_cast<int>(params_.size()), {config.learning_rate, 0.9, 0.999, 1e-8});
  // orthogonal init: sqrt(2) for the ReLU convolutions, 1 for the linear head
  std::mt19937_64 rng(seed);
  for (size_t l = 0; l < convs_.size(); ++l) {
    const ConvSpec& s = convs_[l].spec();
    nn::OrthogonalInit(nn::MlpSpec{s.patch(), {}, s.out_c, nn::Activation::kRelu}, {std::sqrt(2.0)},
                       &rng, params_.data() + conv_offsets_[l]);
  }
  nn::OrthogonalInit(head_.spec(), {1.0}, &rng, params_.data() + head_offset_);
  acts_.resize(convs_.size());
  conv_caches_.resize(convs_.size());
}

void ContrastiveEncoder::SaveTo(BinaryWriter* out) const {
  out->U64(params_.size());
  out->F32Vec(params_);
  out->F32Vec(adam_.m());
  out->F32Vec(adam_.v());
  out->I64(adam_.step());
}

Status ContrastiveEncoder::LoadFrom(BinaryReader* in) {
  const uint64_t n = in->U64();
  if (in->status().ok() && n != params_.size()) {
    return InvalidArgument("the checkpoint's encoder has " + std::to_string(n) +
                           " parameters; this config's has " + std::to_string(params_.size()));
  }
  nn::VecX<float> params(params_.size()), m(params_.size()), v(params_.size());
  in->F32sInto(params.data(), params_.size(), "encoder parameters");
  in->F32sInto(m.data(), params_.size(), "encoder Adam first moments");
  in->F32sInto(v.data(), params_.size(), "encoder Adam second moments");
  const int64_t step = in->I64();
  if (!in->status().ok()) return in->status();
  if (step < 0)
    return InvalidArgument("the checkpoint's encoder is at Adam step " + std::to_string(step));
  params_ = params;
  adam_.m() = m;
  adam_.v() = v;
  adam_.step() = step;
  return Status::Ok();
}

void ContrastiveEncoder::CopyCrop(const Image& image, int x0, int y0, float* out) const {
  const int c = config_.crop;
  for (int y = 0; y < c; ++y) {
    const uint8_t* row = image.rgb.data() + (static_cast<size_t>(y0 + y) * image.width + x0) * 3;
    for (int e = 0; e < c * 3; ++e) *out++ = row[e] / 255.f - 0.5f;
  }
}

void ContrastiveEncoder::Forward(const nn::MatX<float>& in) {
  const nn::MatX<float>* x = &in;
  for (size_t l = 0; l < convs_.size(); ++l) {
    convs_[l].Forward(params_.data() + conv_offsets_[l], *x, &acts_[l], &conv_caches_[l]);
    acts_[l] = acts_[l].cwiseMax(0.f);
    x = &acts_[l];
  }
  head_.Forward(params_.data() + head_offset_, *x, &head_cache_);
}

void ContrastiveEncoder::Backward(const nn::MatX<float>& d_embedding) {
  head_.Backward(params_.data() + head_offset_, d_embedding, &head_cache_,
                 grad_.data() + head_offset_, &d_act_);
  for (size_t l = convs_.size(); l-- > 0;) {
    // through the ReLU: zero where the activation was off
    d_act_.array() *= (acts_[l].array() > 0.f).cast<float>();
    convs_[l].Backward(params_.data() + conv_offsets_[l], d_act_, &conv_caches_[l],
                       grad_.data() + conv_offsets_[l], l > 0 ? &d_prev_ : nullptr);
    if (l > 0) d_act_.swap(d_prev_);
  }
}

StatusOr<EncoderTrainStats> ContrastiveEncoder::Train(const std::vector<Image>& frames, int steps,
                                                      std::mt19937_64* rng) {
  CLRVIS_RETURN_IF_ERROR(config_.Validate("encoder config", image_size_));
  if (frames.size() < 2) return InvalidArgument("contrastive training needs at least 2 frames");
  for (const Image& f : frames) {
    if (f.width != image_size_ || f.height != image_size_) {
      return InvalidArgument("frame of " + std::to_string(f.width) + "x" +
                             std::to_string(f.height) + ", the encoder takes " +
                             std::to_string(image_size_) + "x" + std::to_string(image_size_));
    }
  }
  const int b = std::min<int>(config_.batch_size, static_cast<int>(frames.size()));
  const int size = config_.crop * config_.crop * 3;
  std::uniform_int_distribution<int> pick(0, static_cast<int>(frames.size()) - 1);
  std::uniform_int_distribution<int> offset(0, image_size_ - config_.crop);
  EncoderTrainStats stats;
  nn::MatX<float> d_z;
  for (int step = 0; step < steps; ++step) {
    // B distinct frames; columns 0..B-1 one crop of each, B..2B-1 another crop of the same
    batch_.resize(size, 2 * b);
    std::vector<int> chosen;
    while (static_cast<int>(chosen.size()) < b) {
      const int f = pick(*rng);
      if (std::find(chosen.begin(), chosen.end(), f) == chosen.end()) chosen.push_back(f);
    }
    for (int k = 0; k < b; ++k) {
      for (int view = 0; view < 2; ++view) {
        const int x0 = offset(*rng), y0 = offset(*rng);
        CopyCrop(frames[chosen[k]], x0, y0, batch_.col(view * b + k).data());
      }
    }
    Forward(batch_);
    double top1 = 0;
    const double loss = NtXentLoss(head_cache_.z.back(), config_.temperature, &d_z, &top1);
    grad_.setZero();
    Backward(d_z);
    adam_.Step(grad_.data(), params_.data());
    if (step == 0) stats.first_loss = loss;
    stats.last_loss = loss;
    stats.last_top1 = top1;
    stats.steps = step + 1;
  }
  return stats;
}

Status ContrastiveEncoder::Embed(const std::vector<Image>& frames, nn::MatX<float>* out) {
  const int size = config_.crop * config_.crop * 3;
  const int centre = (image_size_ - config_.crop) / 2;
  out->resize(config_.embedding_dim, static_cast<Eigen::Index>(frames.size()));
  constexpr int kChunk = 100;
  for (size_t start = 0; start < frames.size(); start += kChunk) {
    const int n = static_cast<int>(std::min<size_t>(kChunk, frames.size() - start));
    batch_.resize(size, n);
    for (int k = 0; k < n; ++k) {
      const Image& f = frames[start + k];
      if (f.width != image_size_ || f.height != image_size_) {
        return InvalidArgument("frame " + std::to_string(start + k) + " is " +
                               std::to_string(f.width) + "x" + std::to_string(f.height));
      }
      CopyCrop(f, centre, centre, batch_.col(k).data());
    }
    Forward(batch_);
    out->middleCols(static_cast<Eigen::Index>(start), n) = head_cache_.z.back();
  }
  return Status::Ok();
}

}  // namespace clrvis
