#include "embedder/encoder.h"

#include <cmath>

#include "core/thread_pool.h"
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
  if (later_steps < -1) {
    return FieldError(file, "encoder.later_steps", "a number >= 0, or -1 (as encoder.steps)");
  }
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
  f->Read("later_steps", &out->later_steps);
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
  if (in->status().ok() && n != static_cast<uint64_t>(params_.size())) {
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

void ContrastiveEncoder::ForwardConvs(Shard* shard) const {
  shard->acts.resize(convs_.size());
  shard->caches.resize(convs_.size());
  const nn::MatX<float>* x = &shard->input;
  for (size_t l = 0; l < convs_.size(); ++l) {
    convs_[l].Forward(params_.data() + conv_offsets_[l], *x, &shard->acts[l], &shard->caches[l]);
    shard->acts[l] = shard->acts[l].cwiseMax(0.f);
    x = &shard->acts[l];
  }
}

void ContrastiveEncoder::HeadRows(int64_t r0, int64_t r1, const nn::MatX<float>& in,
                                  Eigen::Ref<nn::MatX<float>> z) const {
  const nn::MlpSpec& head = head_.spec();
  Eigen::Map<const nn::MatX<float>> w(params_.data() + head_offset_, head.output, head.input);
  Eigen::Map<const nn::VecX<float>> b(params_.data() + head_offset_ + head.output * head.input,
                                      head.output);
  z.middleRows(r0, r1 - r0).noalias() = w.middleRows(r0, r1 - r0) * in;
  z.middleRows(r0, r1 - r0).colwise() += b.segment(r0, r1 - r0);
}

void ContrastiveEncoder::BackwardConvs(Shard* shard,
                                       const Eigen::Ref<const nn::MatX<float>>& d_in) const {
  shard->d_act = d_in;
  shard->conv_grad.setZero(head_offset_);
  for (size_t l = convs_.size(); l-- > 0;) {
    // through the ReLU: zero where the activation was off
    shard->d_act.array() *= (shard->acts[l].array() > 0.f).cast<float>();
    convs_[l].Backward(params_.data() + conv_offsets_[l], shard->d_act, &shard->caches[l],
                       shard->conv_grad.data() + conv_offsets_[l],
                       l > 0 ? &shard->d_prev : nullptr);
    if (l > 0) shard->d_act.swap(shard->d_prev);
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
  const int columns = 2 * b;
  const int size = config_.crop * config_.crop * 3;
  const nn::MlpSpec& head = head_.spec();
  const int num_shards = NumPieces(columns, kShardColumns);
  // the head (a matrix product over the whole batch) goes by fixed blocks of rows: of its
  // output forward, of its weight gradient and of its input gradient backward
  const int out_blocks = NumPieces(head.output, kHeadRows);
  const int in_blocks = NumPieces(head.input, kHeadInputRows);
  shards_.resize(num_shards);
  z_.resize(head.output, columns);
  head_input_.resize(head.input, columns);
  d_head_input_.resize(head.input, columns);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(frames.size()) - 1);
  std::uniform_int_distribution<int> offset(0, image_size_ - config_.crop);
  EncoderTrainStats stats;
  if (steps_done_ != nullptr) steps_done_->store(0, std::memory_order_relaxed);
  std::vector<int> chosen;
  std::vector<std::pair<int, int>> corner(columns);
  Eigen::Map<const nn::MatX<float>> w(params_.data() + head_offset_, head.output, head.input);
  Eigen::Map<nn::MatX<float>> dw(grad_.data() + head_offset_, head.output, head.input);
  for (int step = 0; step < steps; ++step) {
    // B distinct frames; columns 0..B-1 one crop of each, B..2B-1 another crop of the same
    chosen.clear();
    while (static_cast<int>(chosen.size()) < b) {
      const int f = pick(*rng);
      if (std::find(chosen.begin(), chosen.end(), f) == chosen.end()) chosen.push_back(f);
    }
    for (int k = 0; k < b; ++k) {
      for (int view = 0; view < 2; ++view) {
        const int x0 = offset(*rng), y0 = offset(*rng);
        corner[view * b + k] = {x0, y0};
      }
    }
    ParallelFor(pool_, num_shards, [&](int s, int) {
      int64_t begin, end;
      PieceRange(columns, kShardColumns, s, &begin, &end);
      Shard& shard = shards_[s];
      shard.input.resize(size, end - begin);
      for (int64_t c = begin; c < end; ++c) {
        CopyCrop(frames[chosen[c % b]], corner[c].first, corner[c].second,
                 shard.input.col(c - begin).data());
      }
      ForwardConvs(&shard);
      head_input_.middleCols(begin, end - begin) = shard.acts.back();
    });
    ParallelFor(pool_, out_blocks, [&](int block, int) {
      int64_t r0, r1;
      PieceRange(head.output, kHeadRows, block, &r0, &r1);
      HeadRows(r0, r1, head_input_, z_);
    });
    double top1 = 0;
    const double loss = NtXentLoss(z_, config_.temperature, &d_z_, &top1);
    ParallelFor(pool_, out_blocks + in_blocks, [&](int task, int) {
      int64_t r0, r1;
      if (task < out_blocks) {  // dW = dz input^T
        PieceRange(head.output, kHeadRows, task, &r0, &r1);
        dw.middleRows(r0, r1 - r0).noalias() =
            d_z_.middleRows(r0, r1 - r0) * head_input_.transpose();
      } else {  // d input = W^T dz
        PieceRange(head.input, kHeadInputRows, task - out_blocks, &r0, &r1);
        d_head_input_.middleRows(r0, r1 - r0).noalias() =
            w.middleCols(r0, r1 - r0).transpose() * d_z_;
      }
    });
    ParallelFor(pool_, num_shards, [&](int s, int) {
      int64_t begin, end;
      PieceRange(columns, kShardColumns, s, &begin, &end);
      BackwardConvs(&shards_[s], d_head_input_.middleCols(begin, end - begin));
    });
    grad_.segment(head_offset_ + head.output * head.input, head.output) = d_z_.rowwise().sum();
    // the convolutions' gradient: the shards' in shard order
    grad_.head(head_offset_) = shards_[0].conv_grad;
    for (int s = 1; s < num_shards; ++s) grad_.head(head_offset_) += shards_[s].conv_grad;
    adam_.Step(grad_.data(), params_.data(), pool_);
    if (step == 0) stats.first_loss = loss;
    stats.last_loss = loss;
    stats.last_top1 = top1;
    stats.steps = step + 1;
    if (steps_done_ != nullptr) steps_done_->store(step + 1, std::memory_order_relaxed);
  }
  return stats;
}

Status ContrastiveEncoder::Embed(const std::vector<Image>& frames, nn::MatX<float>* out) {
  const int size = config_.crop * config_.crop * 3;
  const int centre = (image_size_ - config_.crop) / 2;
  for (size_t k = 0; k < frames.size(); ++k) {
    const Image& f = frames[k];
    if (f.width != image_size_ || f.height != image_size_) {
      return InvalidArgument("frame " + std::to_string(k) + " is " + std::to_string(f.width) + "x" +
                             std::to_string(f.height));
    }
  }
  const int64_t n = static_cast<int64_t>(frames.size());
  out->resize(config_.embedding_dim, n);
  workers_.resize(pool_ != nullptr ? pool_->threads() : 1);
  ParallelFor(pool_, NumPieces(n, kShardColumns), [&](int piece, int worker) {
    int64_t begin, end;
    PieceRange(n, kShardColumns, piece, &begin, &end);
    Shard& shard = workers_[worker];
    shard.input.resize(size, end - begin);
    for (int64_t k = begin; k < end; ++k) {
      CopyCrop(frames[k], centre, centre, shard.input.col(k - begin).data());
    }
    ForwardConvs(&shard);
    HeadRows(0, config_.embedding_dim, shard.acts.back(), out->middleCols(begin, end - begin));
  });
  return Status::Ok();
}

}  // namespace clrvis
