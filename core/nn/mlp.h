// Mlp<S>: a multilayer perceptron over a flat parameter vector, with a hand-written backward
// pass. Observations are columns: an input batch is an (input x B) matrix.
//
// Spec, parameters and workspace are apart: MlpSpec says the shape, the parameters are any
// contiguous span of NumParams() scalars (layer by layer: W as out x in column-major, then b),
// and MlpCache holds the activations of one forward pass for the backward one. After the first
// call with a given batch size nothing allocates. An Mlp is immutable and may be shared by
// threads; a cache belongs to one thread.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis::nn {

template <typename S>
using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;

enum class Activation { kTanh, kRelu };

StatusOr<Activation> ParseActivation(const std::string& name);
const char* ActivationName(Activation a);

// Bounds on every shape, whatever it came from (a config, a message, a file): Validate() checks
// them in 64-bit arithmetic before anything of the shape's size is allocated or read.
inline constexpr int kMaxMlpWidth = 65536;
inline constexpr int kMaxMlpLayers = 64;
inline constexpr int64_t kMaxMlpParams = int64_t{1} << 24;  // 16.8M scalars, 64 MiB of floats

struct MlpSpec {
  int input = 0;
  std::vector<int> hidden;  // widths of the hidden layers, each followed by the activation
  int output = 0;           // the output layer is linear
  Activation activation = Activation::kTanh;

  int num_layers() const { return static_cast<int>(hidden.size()) + 1; }
  int in_of(int layer) const { return layer == 0 ? input : hidden[layer - 1]; }
  int out_of(int layer) const { return layer == num_layers() - 1 ? output : hidden[layer]; }
  // In 64 bits, so that no shape overflows them (Validate() bounds them further).
  int64_t NumParams() const;
  // offset of layer l's W in the flat vector; its b follows W
  int64_t WeightOffset(int layer) const;
  // Sizes in 1..kMaxMlpWidth, at most kMaxMlpLayers layers and kMaxMlpParams parameters.
  Status Validate() const;
};

template <typename S>
struct MlpCache {
  std::vector<MatX<S>> z;     // z[0] input, z[l] output of layer l-1 (after activation)
  MatX<S> delta, delta_prev;  // backward workspaces
};

template <typename S>
class Mlp {
 public:
  explicit Mlp(MlpSpec spec) : spec_(std::move(spec)) {}
  const MlpSpec& spec() const { return spec_; }

  // Runs the net on x (input x B); the output is cache->z.back() (output x B).
  void Forward(const S* params, const Eigen::Ref<const MatX<S>>& x, MlpCache<S>* cache) const;

  // Given dL/d(output) (output x B) for the last Forward on `cache`, adds dL/d(params) to
  // grad[NumParams] and, if d_input is not null, writes dL/d(input) (input x B).
  void Backward(const S* params, const Eigen::Ref<const MatX<S>>& d_output, MlpCache<S>* cache,
                S* grad, MatX<S>* d_input = nullptr) const;

  // Output of the last hidden layer (the "penultimate" embedding), hidden.back() x B.
  const MatX<S>& Penultimate(const MlpCache<S>& cache) const { return cache.z[cache.z.size() - 2]; }

 private:
  MlpSpec spec_;
};

}  // namespace clrvis::nn
