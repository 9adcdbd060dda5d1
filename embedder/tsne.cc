#include "embedder/tsne.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "core/yaml_fields.h"
#include "embedder/pca.h"
#include "embedder/tsne_kernel.h"

namespace clrvis {

Status TsneConfig::Validate(const std::string& where, int num_points) const {
  if (!(perplexity >= 1.0)) return FieldError(where, "tsne.perplexity", "a number >= 1");
  // sklearn's rule: perplexity must be less than the number of points
  if (num_points > 0 && !(perplexity < num_points)) {
    return FieldError(where, "tsne.perplexity",
                      "less than the number of points (" + std::to_string(num_points) + "), got " +
                          std::to_string(perplexity));
  }
  if (iterations < 1 || exaggeration_iterations < 0 || exaggeration_iterations > iterations) {
    return FieldError(where, "tsne.iterations",
                      "iterations >= 1 and 0 <= exaggeration_iterations <= iterations");
  }
  if (!(early_exaggeration >= 1.0)) {
    return FieldError(where, "tsne.early_exaggeration", "a number >= 1");
  }
  if (grid_min_points < 0) {
    return FieldError(where, "tsne.grid_min_points",
                      "a number of points >= 0 (maps this large or larger use the grid)");
  }
  if (!(learning_rate >= 0.0)) {
    return FieldError(where, "tsne.learning_rate", "a number >= 0 (0 = auto)");
  }
  return Status::Ok();
}

void ReadFields(YamlFields* f, TsneConfig* out) {
  f->Read("perplexity", &out->perplexity);
  f->Read("iterations", &out->iterations);
  f->Read("exaggeration_iterations", &out->exaggeration_iterations);
  f->Read("early_exaggeration", &out->early_exaggeration);
  f->Read("learning_rate", &out->learning_rate);
  f->Read("pca_init", &out->pca_init);
  f->Read("seed", &out->seed);
  f->Read("grid_min_points", &out->grid_min_points);
}

StatusOr<SparseAffinities> ComputeAffinities(const Eigen::MatrixXd& x, double perplexity) {
  const int n = static_cast<int>(x.rows());
  if (n < 2) return InvalidArgument("t-SNE needs at least 2 points, got " + std::to_string(n));
  if (!x.allFinite()) return InvalidArgument("t-SNE input has NaN or infinite values");
  if (!(perplexity >= 1.0 && perplexity < n)) {
    return InvalidArgument("perplexity " + std::to_string(perplexity) +
                           " must be >= 1 and less than the number of points (" +
                           std::to_string(n) + ")");
  }
  const int k = std::min(n - 1, static_cast<int>(3.0 * perplexity + 1.0));
  SparseAffinities cond;  // conditional p_j|i, row by row
  cond.n = n;
  cond.row_start.resize(n + 1);
  cond.col.resize(static_cast<size_t>(n) * k);
  cond.val.resize(static_cast<size_t>(n) * k);
  cond.row_entropy.resize(n);
  cond.target_entropy = std::log(perplexity);

  // squared distances |a|^2 + |b|^2 - 2 a.b, one block of 64 points at a time: a small reused
  // buffer instead of an N x N matrix (whose first touch alone costs more than the GEMM)
  const Eigen::VectorXd norms = x.rowwise().squaredNorm();
  const Eigen::MatrixXd xt = x.transpose();
  constexpr int kBlock = 64;
  Eigen::MatrixXd gram(n, kBlock);
  std::vector<int> order(k);
  std::vector<double> sample;
  std::vector<std::pair<double, int>> near;  // (squared distance, index) of the candidates
  near.reserve(n);
  std::vector<double> di(n), dist(k), p(k);
  for (int block = 0; block < n; block += kBlock) {
    const int width = std::min(kBlock, n - block);
    gram.leftCols(width).noalias() = x * xt.middleCols(block, width);
    for (int c = 0; c < width; ++c) {
      const int i = block + c;
      for (int a = 0; a < n; ++a) di[a] = norms(a) + norms(i) - 2.0 * gram(a, c);
      // the k nearest others of point i, ties by index (so the result is deterministic): the
      // k least of the pairs (squared distance, index). A threshold first: the k-th least
      // distance of a sample of the others (every stride-th), which at least k others are
      // within; of the others within it (about stride * k) the k least are selected, in order
      const int stride = std::max(1, n / (8 * k));
      sample.clear();
      for (int a = 0; a < n; a += stride) {
        if (a != i) sample.push_back(di[a]);
      }
      double threshold = std::numeric_limits<double>::infinity();
      if (static_cast<int>(sample.size()) >= k) {
        std::nth_element(sample.begin(), sample.begin() + (k - 1), sample.end());
        threshold = sample[k - 1];
      }
      near.clear();
      for (int a = 0; a < n; ++a) {
        if (di[a] <= threshold && a != i) near.emplace_back(di[a], a);
      }
      std::nth_element(near.begin(), near.begin() + (k - 1), near.end());
      std::sort(near.begin(), near.begin() + k);
      for (int m = 0; m < k; ++m) order[m] = near[m].second;
      const double nearest = std::max(0.0, di[order[0]]);
      for (int m = 0; m < k; ++m) dist[m] = std::max(0.0, di[order[m]]) - nearest;
      // beta = 1 / (2 sigma^2) with H(p) = log(perplexity): Newton steps on the monotone
      // H(beta) (dH/dbeta = -beta Var_p[d]) inside a bisection bracket that catches overshoots.
      // Distances are shifted by the nearest one; p is unchanged by the shift.
      double beta = 1.0 / std::max(1e-12, dist[k - 1]);
      double lo = 0.0, hi = std::numeric_limits<double>::infinity();
      double entropy = 0;
      for (int step = 0; step < 100; ++step) {
        double sum = 0, mean_d = 0, mean_d2 = 0;
        for (int m = 0; m < k; ++m) {
          p[m] = std::exp(-dist[m] * beta);
          sum += p[m];
          mean_d += dist[m] * p[m];
          mean_d2 += dist[m] * dist[m] * p[m];
        }
        mean_d /= sum;
        mean_d2 /= sum;
        entropy = std::log(sum) + beta * mean_d;
        for (int m = 0; m < k; ++m) p[m] /= sum;
        const double diff = entropy - cond.target_entropy;
        if (std::abs(diff) < 1e-5) break;
        if (diff > 0) {
          lo = beta;  // too flat: narrow the kernel
        } else {
          hi = beta;
        }
        const double slope = -beta * (mean_d2 - mean_d * mean_d);
        double next = slope < 0 ? beta - diff / slope : -1.0;
        if (!(next > lo && next < hi)) {  // Newton left the bracket: bisect instead
          next = std::isinf(hi) ? 2.0 * std::max(beta, lo) : 0.5 * (lo + hi);
        }
        beta = next;
      }
      cond.row_entropy[i] = entropy;
      for (int m = 0; m < k; ++m) {
        cond.col[static_cast<size_t>(i) * k + m] = order[m];
        cond.val[static_cast<size_t>(i) * k + m] = p[m];
      }
    }
  }
  for (int i = 0; i <= n; ++i) cond.row_start[i] = i * k;

  // symmetrise: p_ij = (p_j|i + p_i|j) / 2n, CSR with sorted columns (counting sort by row)
  SparseAffinities sym;
  sym.n = n;
  sym.row_entropy = std::move(cond.row_entropy);
  sym.target_entropy = cond.target_entropy;
  std::vector<int> count(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    count[i + 1] += k;
    for (int m = 0; m < k; ++m) ++count[cond.col[static_cast<size_t>(i) * k + m] + 1];
  }
  for (int i = 0; i < n; ++i) count[i + 1] += count[i];
  std::vector<std::pair<int, double>> entries(static_cast<size_t>(count[n]));
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (int i = 0; i < n; ++i) {
    for (int m = 0; m < k; ++m) {
      const size_t e = static_cast<size_t>(i) * k + m;
      const int j = cond.col[e];
      const double v = cond.val[e] / (2.0 * n);
      entries[fill[i]++] = {j, v};
      entries[fill[j]++] = {i, v};
    }
  }
  sym.row_start.assign(1, 0);
  sym.col.reserve(entries.size());
  sym.val.reserve(entries.size());
  for (int i = 0; i < n; ++i) {
    std::sort(entries.begin() + count[i], entries.begin() + count[i + 1]);
    for (int e = count[i]; e < count[i + 1]; ++e) {
      if (e > count[i] && entries[e].first == entries[e - 1].first) {
        sym.val.back() += entries[e].second;  // j was in i's list and i in j's
      } else {
        sym.col.push_back(entries[e].first);
        sym.val.push_back(entries[e].second);
      }
    }
    sym.row_start.push_back(static_cast<int>(sym.col.size()));
  }
  return sym;
}

void TsneGradient(const SparseAffinities& p, const float* pval, const float* px, const float* py,
                  float exaggeration, TsneWorkspace* w, float* dx, float* dy) {
  const int n = p.n;
  w->sum_q.resize(n);
  w->fx.resize(n);
  w->fy.resize(n);
  if (w->grid) {
    w->grid->Compute(n, px, py, w->sum_q.data(), w->fx.data(), w->fy.data());
  } else {
    TsneRepulsion(n, px, py, w->sum_q.data(), w->fx.data(), w->fy.data());
  }
  double z = 0;
  for (int i = 0; i < n; ++i) z += w->sum_q[i];
  const float inv_z = static_cast<float>(1.0 / z);
  w->ax.resize(n);
  w->ay.resize(n);
  TsneAttraction(n, p.row_start.data(), p.col.data(), pval, px, py, w->ax.data(), w->ay.data());
  for (int i = 0; i < n; ++i) {
    dx[i] = 4.f * (exaggeration * w->ax[i] - w->fx[i] * inv_z);
    dy[i] = 4.f * (exaggeration * w->ay[i] - w->fy[i] * inv_z);
  }
}

double KlDivergence(const SparseAffinities& p, const Eigen::MatrixXd& e) {
  const int n = p.n;
  // Z over all pairs in double, each pair once (the rows of 2 coordinate arrays vectorise)
  std::vector<double> ex(n), ey(n);
  for (int i = 0; i < n; ++i) {
    ex[i] = e(i, 0);
    ey[i] = e(i, 1);
  }
  double z = 0;
  for (int i = 0; i < n; ++i) {
    double row = 0;
    for (int j = i + 1; j < n; ++j) {
      const double dx = ex[i] - ex[j], dy = ey[i] - ey[j];
      row += 1.0 / (1.0 + dx * dx + dy * dy);
    }
    z += 2.0 * row;
  }
  double kl = 0;
  for (int i = 0; i < n; ++i) {
    for (int k = p.row_start[i]; k < p.row_start[i + 1]; ++k) {
      const int j = p.col[k];
      const double pij = p.val[k];
      if (pij <= 0) continue;
      const double dx = ex[i] - ex[j], dy = ey[i] - ey[j];
      const double qij = 1.0 / (1.0 + dx * dx + dy * dy) / z;
      kl += pij * std::log(pij / std::max(qij, 1e-300));
    }
  }
  return kl;
}

StatusOr<TsneResult> RunTsne(const Eigen::MatrixXd& x, const TsneConfig& config,
                             const std::function<void(int)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(x.rows());
  CLRVIS_RETURN_IF_ERROR(config.Validate("t-SNE config", n));
  CLRVIS_ASSIGN_OR_RETURN(SparseAffinities p, ComputeAffinities(x, config.perplexity));

  // initial embedding: the first two principal components scaled to std 1e-4 (sklearn)
  std::vector<float> px(n), py(n);
  if (config.pca_init && x.cols() >= 2) {
    CLRVIS_ASSIGN_OR_RETURN(Eigen::MatrixXd init, PcaProject(x, 2));
    const double mean = init.col(0).mean();
    const double sd = std::sqrt((init.col(0).array() - mean).square().mean());
    const double scale = sd > 0 ? 1e-4 / sd : 1.0;
    for (int i = 0; i < n; ++i) {
      px[i] = static_cast<float>(init(i, 0) * scale);
      py[i] = static_cast<float>(init(i, 1) * scale);
    }
  } else {
    std::mt19937_64 rng(config.seed);
    std::normal_distribution<double> normal(0.0, 1e-4);
    for (int i = 0; i < n; ++i) {
      px[i] = static_cast<float>(normal(rng));
      py[i] = static_cast<float>(normal(rng));
    }
  }
  const double lr = config.learning_rate > 0 ? config.learning_rate
                                             : std::max(n / config.early_exaggeration, 50.0);
  std::vector<float> ux(n, 0.f), uy(n, 0.f), gx(n, 1.f), gy(n, 1.f);  // updates and gains
  std::vector<float> dx(n), dy(n);
  std::vector<float> pval(p.val.begin(), p.val.end());
  TsneWorkspace workspace;
  if (n >= config.grid_min_points) workspace.grid = std::make_unique<TsneGridRepulsion>();
  for (int it = 0; it < config.iterations; ++it) {
    const bool early = it < config.exaggeration_iterations;
    const float exaggeration = early ? static_cast<float>(config.early_exaggeration) : 1.f;
    const float momentum = static_cast<float>(early ? config.momentum_early : config.momentum_late);
    TsneGradient(p, pval.data(), px.data(), py.data(), exaggeration, &workspace, dx.data(),
                 dy.data());
    // delta-bar-delta gains and momentum (sklearn's _gradient_descent)
    const float min_gain = static_cast<float>(config.min_gain);
    const float step = static_cast<float>(lr);
    for (int i = 0; i < n; ++i) {
      gx[i] = (ux[i] * dx[i] < 0.f) ? gx[i] + 0.2f : std::max(gx[i] * 0.8f, min_gain);
      gy[i] = (uy[i] * dy[i] < 0.f) ? gy[i] + 0.2f : std::max(gy[i] * 0.8f, min_gain);
      ux[i] = momentum * ux[i] - step * gx[i] * dx[i];
      uy[i] = momentum * uy[i] - step * gy[i] * dy[i];
      px[i] += ux[i];
      py[i] += uy[i];
    }
    if (progress && (it + 1) % 50 == 0) progress(it + 1);
  }
  TsneResult result;
  result.embedding.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    result.embedding(i, 0) = px[i];
    result.embedding(i, 1) = py[i];
  }
  result.kl_divergence = KlDivergence(p, result.embedding);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace clrvis
