#include "core/nn/mlp.h"

namespace clrvis::nn {

StatusOr<Activation> ParseActivation(const std::string& name) {
  if (name == "tanh") return Activation::kTanh;
  if (name == "relu") return Activation::kRelu;
  return InvalidArgument("unknown activation '" + name + "': expected tanh or relu");
}

const char* ActivationName(Activation a) { return a == Activation::kTanh ? "tanh" : "relu"; }

int64_t MlpSpec::WeightOffset(int layer) const {
  int64_t n = 0;
  for (int l = 0; l < layer; ++l) {
    n += int64_t{out_of(l)} * in_of(l) + out_of(l);
  }
  return n;
}

int64_t MlpSpec::NumParams() const { return WeightOffset(num_layers()); }

Status MlpSpec::Validate() const {
  const auto width_ok = [](int w) { return w >= 1 && w <= kMaxMlpWidth; };
  const std::string range = " is outside 1.." + std::to_string(kMaxMlpWidth);
  if (!width_ok(input)) return InvalidArgument("MLP input size " + std::to_string(input) + range);
  if (!width_ok(output)) {
    return InvalidArgument("MLP output size " + std::to_string(output) + range);
  }
  if (hidden.size() >= static_cast<size_t>(kMaxMlpLayers)) {
    return InvalidArgument("MLP with " + std::to_string(hidden.size()) +
                           " hidden layers: at most " + std::to_string(kMaxMlpLayers - 1));
  }
  for (int h : hidden) {
    if (!width_ok(h)) return InvalidArgument("MLP hidden width " + std::to_string(h) + range);
  }
  // each layer is at most 2^32 + 2^16 parameters and there are at most 64: no overflow
  if (NumParams() > kMaxMlpParams) {
    return InvalidArgument("MLP with " + std::to_string(NumParams()) + " parameters: at most " +
                           std::to_string(kMaxMlpParams));
  }
  return Status::Ok();
}

template <typename S>
void Mlp<S>::Forward(const S* params, const Eigen::Ref<const MatX<S>>& x,
                     MlpCache<S>* cache) const {
  const int layers = spec_.num_layers();
  const Eigen::Index batch = x.cols();
  cache->z.resize(layers + 1);
  cache->z[0] = x;
  for (int l = 0; l < layers; ++l) {
    const int in = spec_.in_of(l), out = spec_.out_of(l);
    const S* w = params + spec_.WeightOffset(l);
    Eigen::Map<const MatX<S>> W(w, out, in);
    Eigen::Map<const VecX<S>> b(w + Eigen::Index{out} * in, out);
    MatX<S>& z = cache->z[l + 1];
    z.resize(out, batch);
    z.noalias() = W * cache->z[l];
    z.colwise() += b;
    if (l + 1 < layers) {
      if (spec_.activation == Activation::kTanh) {
        z = z.array().tanh();
      } else {
        z = z.array().max(S(0));
      }
    }
  }
}

template <typename S>
void Mlp<S>::Backward(const S* params, const Eigen::Ref<const MatX<S>>& d_output,
                      MlpCache<S>* cache, S* grad, MatX<S>* d_input) const {
  const int layers = spec_.num_layers();
  MatX<S>& delta = cache->delta;
  MatX<S>& prev = cache->delta_prev;
  delta = d_output;  // dL/d(pre-activation) of the output layer: it is linear
  for (int l = layers - 1; l >= 0; --l) {
    const int in = spec_.in_of(l), out = spec_.out_of(l);
    const int64_t offset = spec_.WeightOffset(l);
    Eigen::Map<const MatX<S>> W(params + offset, out, in);
    Eigen::Map<MatX<S>> dW(grad + offset, out, in);
    Eigen::Map<VecX<S>> db(grad + offset + Eigen::Index{out} * in, out);
    // d_loss_d_W = delta * input^T, d_loss_d_b = sum of delta over the batch
    dW.noalias() += delta * cache->z[l].transpose();
    db.noalias() += delta.rowwise().sum();
    if (l == 0 && d_input == nullptr) break;
    // d_loss_d_input = W^T delta, then through the previous layer's activation
    prev.resize(in, delta.cols());
    prev.noalias() = W.transpose() * delta;
    if (l == 0) {
      *d_input = prev;
      break;
    }
    const MatX<S>& a = cache->z[l];
    if (spec_.activation == Activation::kTanh) {
      prev.array() *= S(1) - a.array().square();  // d tanh = 1 - tanh^2
    } else {
      prev.array() *= (a.array() > S(0)).template cast<S>();
    }
    delta.swap(prev);
  }
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace clrvis::nn
