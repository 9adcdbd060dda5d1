// ContrastiveEncoder: the image half of the map's embedding (the paper's "CL" network). A small
// conv net in Eigen (3x3 stride-2 convolutions with ReLU, then a linear layer to the embedding),
// trained afresh or fine-tuned on each round's frames with SimCLR's NT-Xent loss on two random
// crops of each frame (CURL's augmentation: random crop of the 100x100 frame for both anchor and
// positive). Frames are RGB, HWC, scaled to [-0.5, 0.5]. Parameters are one flat vector,
// trained by Adam.
//
// On every core, the same bits on any number: a batch is cut into fixed shards of
// kShardColumns crops, each shard's convolutions forward and backward are tasks of a
// ThreadPool (core/thread_pool.h), their gradients summed in shard order; the linear head, one
// matrix product over the whole batch, is cut into fixed blocks of rows, Adam into fixed pieces.
// The loss (NT-Xent over the whole batch) and the random draws stay on the calling thread. Not
// thread-safe itself: one caller at a time.
#pragma once

#include <atomic>
#include <cstdint>
#include <random>
#include <vector>

#include "core/binary_io.h"
#include "core/image.h"
#include "core/nn/mlp.h"
#include "core/nn/optim.h"
#include "embedder/conv.h"

namespace clrvis {

class ThreadPool;
class YamlFields;

struct EncoderConfig {
  int crop = 84;                             // CURL crops 84x84 out of 100x100
  std::vector<int> channels = {32, 32, 64};  // one 3x3 stride-2 convolution per entry
  int embedding_dim = 512;                   // paper ("CL embedding dim")
  int batch_size = 50;                       // paper ("CL batch size")
  double learning_rate = 5e-5;               // paper ("CL learning rate")
  double temperature = 0.1;                  // NT-Xent temperature (SimCLR's range 0.1-0.5)
  int steps = 100;                           // per round: ~8.5 s of ~10 s (bench/RESULTS.md)
  // steps in each round after round 0 (the encoder is fine-tuned across rounds); -1: `steps`.
  // bench/RESULTS.md, "The encoder's budget on recorded rounds"
  int later_steps = -1;
  int StepsOf(uint32_t round) const { return round == 0 || later_steps < 0 ? steps : later_steps; }
  Status Validate(const std::string& file, int image_size) const;
};
void ReadFields(YamlFields* fields, EncoderConfig* out);

struct EncoderTrainStats {
  int steps = 0;
  double first_loss = 0, last_loss = 0;
  double last_top1 = 0;  // fraction of crops whose nearest other crop was their partner
};

class ContrastiveEncoder {
 public:
  ContrastiveEncoder(int image_size, const EncoderConfig& config, uint64_t seed);

  // Runs the batch's shards on `pool` (null: on the calling thread); the results are the same.
  void set_pool(ThreadPool* pool) { pool_ = pool; }
  // Counts the steps of each Train call as they finish (from 0; for a status thread to read).
  void set_step_counter(std::atomic<int>* steps_done) { steps_done_ = steps_done; }
  static constexpr int kShardColumns = 10;
  static constexpr int kHeadRows = 64;        // of the head's output (its weight gradient)
  static constexpr int kHeadInputRows = 512;  // of its input gradient

  // `steps` minibatches of batch_size frames drawn from `frames`, two random crops each.
  StatusOr<EncoderTrainStats> Train(const std::vector<Image>& frames, int steps,
                                    std::mt19937_64* rng);
  // Embeddings of the centre crops, embedding_dim x N.
  Status Embed(const std::vector<Image>& frames, nn::MatX<float>* out);

  // The parameters and Adam's state, as one part of a checkpoint; a part of another shape is
  // refused and changes nothing.
  void SaveTo(BinaryWriter* out) const;
  Status LoadFrom(BinaryReader* in);

  int num_params() const { return static_cast<int>(params_.size()); }
  const EncoderConfig& config() const { return config_; }

 private:
  // One shard of a batch: its crops and what its forward pass leaves for the backward one.
  struct Shard {
    nn::MatX<float> input;              // crop pixels x columns
    std::vector<nn::MatX<float>> acts;  // after each convolution (ReLU applied)
    std::vector<ConvCache<float>> caches;
    nn::MatX<float> d_act, d_prev;
    nn::VecX<float> conv_grad;  // the convolutions' gradient (head_offset_ floats)
  };
  void CopyCrop(const Image& image, int x0, int y0, float* out) const;
  // shard->input -> the activations of its convolutions
  void ForwardConvs(Shard* shard) const;
  // rows [r0, r1) of the embeddings z = W in + b of the head's inputs `in`
  void HeadRows(int64_t r0, int64_t r1, const nn::MatX<float>& in,
                Eigen::Ref<nn::MatX<float>> z) const;
  // dL/d(the head's input) of the shard's columns -> shard->conv_grad
  void BackwardConvs(Shard* shard, const Eigen::Ref<const nn::MatX<float>>& d_in) const;

  int image_size_;
  EncoderConfig config_;
  std::vector<Conv2d<float>> convs_;
  std::vector<int> conv_offsets_;
  nn::Mlp<float> head_;
  int head_offset_ = 0;
  nn::VecX<float> params_, grad_;
  nn::Adam<float> adam_;
  ThreadPool* pool_ = nullptr;
  std::atomic<int>* steps_done_ = nullptr;
  std::vector<Shard> shards_;   // a training batch's, by shard number
  std::vector<Shard> workers_;  // Embed's, by worker (scratch only)
  // the batch's embeddings, dL/dz, the head's inputs and their gradient
  nn::MatX<float> z_, d_z_, head_input_, d_head_input_;
};

}  // namespace clrvis
