#include "core/nn/mlp.h"

namespace clrvis::nn {

StatusOr<Activation> ParseActivation(const std::string& name) {
  if (name == "tanh") return Activation::kTanh;
  if (name == "relu") return Activation::kRelu;
  return InvalidArgument("unknown activation '" + name + "': expected tanh or relu");
}

const char* ActivationName(Activation a) { return a == Activation::kTanh ? "tanh" : "relu"; }

int MlpSpec::NumParams() const {
  int n = 0;
  for (int l = 0; l < num_layers(); ++l) n += out_of(l) * in_of(l) + out_of(l);
  return n;
}

int MlpSpec::WeightOffset(int layer) const {
  int n = 0;
  for (int l = 0; l < layer; ++l) n += out_of(l) * in_of(l) + out_of(l);
  return n;
}

Status MlpSpec::Validate() const {
  if (input < 1 || output < 1) {
    return InvalidArgument("MLP needs input and output sizes >= 1, got " + std::to_string(input) +
                           " and " + std::to_string(output));
  }
  for (int h : hidden) {
    if (h < 1 || h > 65536) {
      return InvalidArgument("MLP hidden width " + std::to_string(h) + " is outside 1..65536");
    }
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
    Eigen::Map<const VecX<S>> b(w + out * in, out);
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
    const int offset = spec_.WeightOffset(l);
    Eigen::Map<const MatX<S>> W(params + offset, out, in);
    Eigen::Map<MatX<S>> dW(grad + offset, out, in);
    Eigen::Map<VecX<S>> db(grad + offset + out * in, out);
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
