// Conv2d<S>: a 2-D convolution (no padding) over a batch of images, by im2col and one GEMM,
// with its backward pass. Images are columns of (H * W * C) values in HWC order (channel
// fastest), so a convolution's output is directly the GEMM's result: out_c x (P * B) with
// P = out_h * out_w, column-major, is the (out_h * out_w * out_c) x B batch. Parameters are a
// flat span: W as out_c x (k * k * in_c) column-major (patch rows ordered ky, kx, c), then b.
// Immutable; a ConvCache holds one forward pass for its backward (one per thread).
#pragma once

#include "core/nn/mlp.h"

namespace clrvis {

struct ConvSpec {
  int in_c = 3, in_h = 84, in_w = 84;
  int out_c = 32;
  int kernel = 3;
  int stride = 2;

  int out_h() const { return (in_h - kernel) / stride + 1; }
  int out_w() const { return (in_w - kernel) / stride + 1; }
  int patch() const { return kernel * kernel * in_c; }
  int in_size() const { return in_h * in_w * in_c; }
  int out_size() const { return out_h() * out_w() * out_c; }
  int NumParams() const { return out_c * patch() + out_c; }
  Status Validate() const;
};

template <typename S>
struct ConvCache {
  nn::MatX<S> cols;   // patch x (P * B): the im2col of the last input
  nn::MatX<S> dcols;  // backward workspace
};

template <typename S>
class Conv2d {
 public:
  explicit Conv2d(ConvSpec spec) : spec_(spec) {}
  const ConvSpec& spec() const { return spec_; }

  // out (out_size x B) = conv(in (in_size x B)).
  void Forward(const S* params, const nn::MatX<S>& in, nn::MatX<S>* out, ConvCache<S>* cache) const;
  // Adds dL/dparams to grad; writes dL/din if d_in is not null.
  void Backward(const S* params, const nn::MatX<S>& d_out, ConvCache<S>* cache, S* grad,
                nn::MatX<S>* d_in) const;

 private:
  ConvSpec spec_;
};

}  // namespace clrvis
