#include "core/nn/optim.h"

#include <cmath>

#include "core/thread_pool.h"

namespace clrvis::nn {

template <typename S>
Adam<S>::Adam(int num_params, Options options)
    : options_(options), m_(VecX<S>::Zero(num_params)), v_(VecX<S>::Zero(num_params)) {}

template <typename S>
void Adam<S>::Step(const S* grad, S* params, ThreadPool* pool) {
  ++step_;
  const double bc1 = 1.0 - std::pow(options_.beta1, static_cast<double>(step_));
  const double bc2 = 1.0 - std::pow(options_.beta2, static_cast<double>(step_));
  const S b1 = static_cast<S>(options_.beta1), b2 = static_cast<S>(options_.beta2);
  const S step_size = static_cast<S>(options_.lr / bc1);
  const S sqrt_bc2 = static_cast<S>(std::sqrt(bc2));
  const S eps = static_cast<S>(options_.eps);
  // torch: m = b1 m + (1-b1) g; v = b2 v + (1-b2) g^2; p -= lr/bc1 * m / (sqrt(v)/sqrt(bc2) + eps)
  // the same pieces with or without a pool (a multiple of every SIMD width: each starts aligned)
  constexpr int64_t kPiece = 1 << 16;
  auto update = [&](int piece, int) {
    int64_t begin, end;
    PieceRange(m_.size(), kPiece, piece, &begin, &end);
    Eigen::Map<const VecX<S>> g(grad + begin, end - begin);
    Eigen::Map<VecX<S>> p(params + begin, end - begin);
    auto m = m_.segment(begin, end - begin);
    auto v = v_.segment(begin, end - begin);
    m = b1 * m + (S(1) - b1) * g;
    v = b2 * v + (S(1) - b2) * g.cwiseProduct(g);
    p.array() -= step_size * m.array() / (v.array().sqrt() / sqrt_bc2 + eps);
  };
  ParallelFor(pool, NumPieces(m_.size(), kPiece), update);
}

template <typename S>
double ClipGradNorm(S* grad, int n, double max_norm) {
  Eigen::Map<VecX<S>> g(grad, n);
  const double norm = std::sqrt(static_cast<double>(g.squaredNorm()));
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1.0) g *= static_cast<S>(coef);
  return norm;
}

template <typename S>
void OrthogonalInit(const MlpSpec& spec, const std::vector<double>& gains, std::mt19937_64* rng,
                    S* params) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int l = 0; l < spec.num_layers(); ++l) {
    const int rows = spec.out_of(l), cols = spec.in_of(l);
    const double gain = gains.empty() ? 1.0 : gains[std::min<size_t>(l, gains.size() - 1)];
    // QR of a tall normal matrix; signs fixed by diag(R) so the draw is uniform (Haar)
    const bool transpose = rows < cols;
    const int tall = transpose ? cols : rows, wide = transpose ? rows : cols;
    MatX<double> a(tall, wide);
    for (int j = 0; j < wide; ++j) {
      for (int i = 0; i < tall; ++i) a(i, j) = normal(*rng);
    }
    Eigen::HouseholderQR<MatX<double>> qr(a);
    MatX<double> q = qr.householderQ() * MatX<double>::Identity(tall, wide);
    const MatX<double> r = qr.matrixQR().topLeftCorner(wide, wide);
    for (int j = 0; j < wide; ++j) {
      if (r(j, j) < 0) q.col(j) *= -1.0;
    }
    const MatX<double> w = transpose ? MatX<double>(q.transpose()) : q;
    S* out = params + spec.WeightOffset(l);
    for (int j = 0; j < cols; ++j) {
      for (int i = 0; i < rows; ++i) out[j * rows + i] = static_cast<S>(gain * w(i, j));
    }
    for (int i = 0; i < rows; ++i) out[rows * cols + i] = S(0);
  }
}

template class Adam<float>;
template class Adam<double>;
template double ClipGradNorm<float>(float*, int, double);
template double ClipGradNorm<double>(double*, int, double);
template void OrthogonalInit<float>(const MlpSpec&, const std::vector<double>&, std::mt19937_64*,
                                    float*);
template void OrthogonalInit<double>(const MlpSpec&, const std::vector<double>&, std::mt19937_64*,
                                     double*);

}  // namespace clrvis::nn
