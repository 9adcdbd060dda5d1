#include "embedder/nt_xent.h"

#include <cmath>

namespace clrvis {

template <typename S>
double NtXentLoss(const nn::MatX<S>& z, double temperature, nn::MatX<S>* d_z, double* top1) {
  const Eigen::Index n = z.cols(), half = n / 2;
  const nn::VecX<S> norms = z.colwise().norm().transpose().cwiseMax(S(1e-12));
  nn::MatX<S> u = z;
  for (Eigen::Index i = 0; i < n; ++i) u.col(i) /= norms(i);
  const nn::MatX<S> sim = (u.transpose() * u) / static_cast<S>(temperature);
  // g = dL/ds: softmax over j != i, minus 1 at the positive, over n rows
  nn::MatX<S> g = nn::MatX<S>::Zero(n, n);
  double loss = 0;
  int hits = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index pos = i < half ? i + half : i - half;
    double max = -1e300;
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j != i && sim(i, j) > max) {
        max = sim(i, j);
        best = j;
      }
    }
    hits += best == pos;
    double sum = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j != i) sum += std::exp(static_cast<double>(sim(i, j)) - max);
    }
    loss += (-static_cast<double>(sim(i, pos)) + max + std::log(sum)) / n;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const double softmax = std::exp(static_cast<double>(sim(i, j)) - max) / sum;
      g(i, j) = static_cast<S>((softmax - (j == pos ? 1.0 : 0.0)) / n);
    }
  }
  // s = U^T U / tau: dL/dU = U (g + g^T) / tau; then through the normalisation
  const nn::MatX<S> d_u = (u * (g + g.transpose())) / static_cast<S>(temperature);
  d_z->resize(z.rows(), n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const S along = u.col(i).dot(d_u.col(i));
    d_z->col(i) = (d_u.col(i) - along * u.col(i)) / norms(i);
  }
  if (top1 != nullptr) *top1 = static_cast<double>(hits) / n;
  return loss;
}

template double NtXentLoss<float>(const nn::MatX<float>&, double, nn::MatX<float>*, double*);
template double NtXentLoss<double>(const nn::MatX<double>&, double, nn::MatX<double>*, double*);

}  // namespace clrvis
