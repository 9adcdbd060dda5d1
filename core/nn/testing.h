// Test helpers shared by the gradient and learning tests: seeded Gaussian matrices and a
// central-difference gradient check in double.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "core/nn/mlp.h"

namespace clrvis::nn::testing {

inline MatX<double> Gaussian(int rows, int cols, uint64_t seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, scale);
  MatX<double> m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = n(rng);
  return m;
}

// checks grad[i] against (f(x + h e_i) - f(x - h e_i)) / 2h for every i
inline void ExpectGradientMatches(const std::function<double(const VecX<double>&)>& f,
                                  const VecX<double>& x, const VecX<double>& grad,
                                  double tol = 1e-6, double h = 1e-6) {
  ASSERT_EQ(x.size(), grad.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    VecX<double> plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    const double numeric = (f(plus) - f(minus)) / (2 * h);
    EXPECT_NEAR(grad(i), numeric, tol * std::max(1.0, std::abs(numeric))) << "coordinate " << i;
  }
}

}  // namespace clrvis::nn::testing
