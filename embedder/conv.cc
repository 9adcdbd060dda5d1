#include "embedder/conv.h"

#include <cstring>

namespace clrvis {

Status ConvSpec::Validate() const {
  if (in_c < 1 || out_c < 1 || kernel < 1 || stride < 1 || in_h < kernel || in_w < kernel) {
    return InvalidArgument("convolution of " + std::to_string(in_h) + "x" + std::to_string(in_w) +
                           "x" + std::to_string(in_c) + " with kernel " + std::to_string(kernel) +
                           " stride " + std::to_string(stride) + " has no output");
  }
  return Status::Ok();
}

template <typename S>
void Conv2d<S>::Forward(const S* params, const nn::MatX<S>& in, nn::MatX<S>* out,
                        ConvCache<S>* cache) const {
  const ConvSpec& s = spec_;
  const int oh = s.out_h(), ow = s.out_w(), p = oh * ow, k = s.kernel, c = s.in_c;
  const Eigen::Index batch = in.cols();
  nn::MatX<S>& cols = cache->cols;
  cols.resize(s.patch(), p * batch);
  // im2col: column (b, oy, ox) holds the k x k x C patch under output pixel (oy, ox)
  for (Eigen::Index b = 0; b < batch; ++b) {
    const S* image = in.col(b).data();
    for (int oy = 0; oy < oh; ++oy) {
      for (int ox = 0; ox < ow; ++ox) {
        S* dst = cols.col(b * p + oy * ow + ox).data();
        for (int ky = 0; ky < k; ++ky) {
          const S* row = image + ((oy * s.stride + ky) * s.in_w + ox * s.stride) * c;
          std::memcpy(dst + ky * k * c, row, sizeof(S) * k * c);  // kx and c are contiguous
        }
      }
    }
  }
  Eigen::Map<const nn::MatX<S>> w(params, s.out_c, s.patch());
  Eigen::Map<const nn::VecX<S>> bias(params + s.out_c * s.patch(), s.out_c);
  out->resize(s.out_size(), batch);
  Eigen::Map<nn::MatX<S>> r(out->data(), s.out_c, p * batch);
  r.noalias() = w * cols;
  r.colwise() += bias;
}

template <typename S>
void Conv2d<S>::Backward(const S* params, const nn::MatX<S>& d_out, ConvCache<S>* cache, S* grad,
                         nn::MatX<S>* d_in) const {
  const ConvSpec& s = spec_;
  const int oh = s.out_h(), ow = s.out_w(), p = oh * ow, k = s.kernel, c = s.in_c;
  const Eigen::Index batch = d_out.cols();
  Eigen::Map<const nn::MatX<S>> w(params, s.out_c, s.patch());
  Eigen::Map<const nn::MatX<S>> dr(d_out.data(), s.out_c, p * batch);
  Eigen::Map<nn::MatX<S>> dw(grad, s.out_c, s.patch());
  Eigen::Map<nn::VecX<S>> db(grad + s.out_c * s.patch(), s.out_c);
  // d_loss_d_W = dR cols^T, d_loss_d_b = row sums of dR
  dw.noalias() += dr * cache->cols.transpose();
  db.noalias() += dr.rowwise().sum();
  if (d_in == nullptr) return;
  // d_loss_d_cols = W^T dR, then col2im adds each patch back where it came from
  nn::MatX<S>& dcols = cache->dcols;
  dcols.resize(s.patch(), p * batch);
  dcols.noalias() = w.transpose() * dr;
  d_in->setZero(s.in_size(), batch);
  for (Eigen::Index b = 0; b < batch; ++b) {
    S* image = d_in->col(b).data();
    for (int oy = 0; oy < oh; ++oy) {
      for (int ox = 0; ox < ow; ++ox) {
        const S* src = dcols.col(b * p + oy * ow + ox).data();
        for (int ky = 0; ky < k; ++ky) {
          S* row = image + ((oy * s.stride + ky) * s.in_w + ox * s.stride) * c;
          for (int e = 0; e < k * c; ++e) row[e] += src[ky * k * c + e];
        }
      }
    }
  }
}

template class Conv2d<float>;
template class Conv2d<double>;

}  // namespace clrvis
