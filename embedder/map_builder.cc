#include "embedder/map_builder.h"

#include <chrono>
#include <functional>

#include "core/random.h"
#include "embedder/pca.h"

namespace clrvis {
namespace {
double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

Eigen::MatrixXd StandardiseBlock(const Eigen::MatrixXd& block) {
  const Eigen::VectorXd mean = block.rowwise().mean();
  Eigen::MatrixXd centred = block.colwise() - mean;
  const double total_variance = centred.squaredNorm() / std::max<Eigen::Index>(1, block.cols());
  if (total_variance > 0) centred /= std::sqrt(total_variance);
  return centred;
}

MapBuilder::MapBuilder(int image_size, const MapConfig& config, uint64_t seed, ThreadPool* pool)
    : image_size_(image_size), config_(config), seed_(seed), pool_(pool) {}

void MapBuilder::SaveTo(BinaryWriter* out) const {
  out->U64(encoder_ ? 1 : 0);
  if (encoder_) encoder_->SaveTo(out);
}

Status MapBuilder::LoadFrom(BinaryReader* in) {
  const uint64_t has = in->U64();
  if (!in->status().ok()) return in->status();
  if (has == 0) {
    encoder_.reset();
    return Status::Ok();
  }
  auto encoder = std::make_unique<ContrastiveEncoder>(image_size_, config_.encoder, seed_);
  CLRVIS_RETURN_IF_ERROR(encoder->LoadFrom(in));
  encoder->set_pool(pool_);
  encoder_ = std::move(encoder);
  return Status::Ok();
}

const char* MapPhaseName(int phase) {
  switch (phase) {
    case MapProgress::kTraining:
      return "training the encoder";
    case MapProgress::kEmbedding:
      return "embedding";
    case MapProgress::kTsne:
      return "t-SNE";
    default:
      return "idle";
  }
}

StatusOr<MapResult> MapBuilder::Build(uint32_t round, const std::vector<Image>& frames,
                                      const Eigen::MatrixXd* reward_embedding) {
  const Eigen::Index n = static_cast<Eigen::Index>(frames.size());
  if (reward_embedding != nullptr && reward_embedding->cols() != n) {
    return InvalidArgument("reward embedding has " + std::to_string(reward_embedding->cols()) +
                           " columns for " + std::to_string(n) + " frames");
  }
  const bool reward = config_.use_reward && reward_embedding != nullptr;
  // the reward block alone has nothing to map before the first reward model: that round's map
  // is the contrastive encoder's, the only embedding there is
  const bool contrastive = config_.use_contrastive || (config_.use_reward && !reward);
  if (!contrastive && !reward) return InvalidArgument("the map needs at least one embedding block");
  // says how far it is, and idle again however it returns
  auto phase = [this](int p) {
    if (progress_ != nullptr) progress_->phase.store(p, std::memory_order_relaxed);
  };
  struct Idle {
    std::function<void(int)> set;
    ~Idle() { set(MapProgress::kIdle); }
  } idle{phase};
  MapResult result;
  std::vector<Eigen::MatrixXd> blocks;
  if (contrastive) {
    if (!encoder_ || config_.fresh_encoder) {
      encoder_ = std::make_unique<ContrastiveEncoder>(image_size_, config_.encoder,
                                                      SeedOf(seed_, "encoder", {round}));
      encoder_->set_pool(pool_);
    }
    std::mt19937_64 rng(SeedOf(seed_, "map", {round}));
    encoder_->set_step_counter(progress_ != nullptr ? &progress_->train_step : nullptr);
    phase(MapProgress::kTraining);
    auto start = std::chrono::steady_clock::now();
    CLRVIS_ASSIGN_OR_RETURN(result.encoder,
                            encoder_->Train(frames, config_.encoder.StepsOf(round), &rng));
    result.seconds.train = Since(start);
    phase(MapProgress::kEmbedding);
    start = std::chrono::steady_clock::now();
    nn::MatX<float> features;
    CLRVIS_RETURN_IF_ERROR(encoder_->Embed(frames, &features));
    result.seconds.embed = Since(start);
    blocks.push_back(StandardiseBlock(features.cast<double>()));
  }
  if (reward) blocks.push_back(StandardiseBlock(*reward_embedding));
  Eigen::Index rows = 0;
  for (const auto& b : blocks) rows += b.rows();
  result.joint.resize(n, rows);
  Eigen::Index at = 0;
  for (const auto& b : blocks) {
    result.joint.middleCols(at, b.rows()) = b.transpose();
    at += b.rows();
  }
  phase(MapProgress::kTsne);  // PCA first: a fraction of t-SNE's time
  auto start = std::chrono::steady_clock::now();
  const int dim = static_cast<int>(std::min<Eigen::Index>(config_.pca_dim, rows));
  CLRVIS_ASSIGN_OR_RETURN(Eigen::MatrixXd reduced, PcaProject(result.joint, dim));
  result.seconds.pca = Since(start);
  start = std::chrono::steady_clock::now();
  CLRVIS_ASSIGN_OR_RETURN(TsneResult map, RunTsne(reduced, config_.tsne));
  result.seconds.tsne = Since(start);
  result.xy = std::move(map.embedding);
  result.kl_divergence = map.kl_divergence;
  return result;
}

}  // namespace clrvis
