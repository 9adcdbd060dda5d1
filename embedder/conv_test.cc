// Convolution and contrastive-loss gradients by central differences, in double.
#include "embedder/conv.h"

#include <gtest/gtest.h>

#include "core/nn/testing.h"
#include "embedder/nt_xent.h"

namespace clrvis {
namespace {

using nn::MatX;
using nn::VecX;
using nn::testing::ExpectGradientMatches;
using nn::testing::Gaussian;

// L = sum(c .* conv(x)), in the parameters and in the input
TEST(ConvTest, GradientsMatchCentralDifferences) {
  for (ConvSpec spec : {ConvSpec{2, 7, 6, 3, 3, 2}, ConvSpec{3, 5, 5, 2, 2, 1}}) {
    ASSERT_TRUE(spec.Validate().ok());
    Conv2d<double> conv(spec);
    const VecX<double> params = Gaussian(spec.NumParams(), 1, 1);
    const MatX<double> x = Gaussian(spec.in_size(), 2, 2);
    const MatX<double> c = Gaussian(spec.out_size(), 2, 3);
    ConvCache<double> cache;
    MatX<double> out, d_x;
    conv.Forward(params.data(), x, &out, &cache);
    ASSERT_EQ(out.rows(), spec.out_size());
    VecX<double> grad = VecX<double>::Zero(spec.NumParams());
    conv.Backward(params.data(), c, &cache, grad.data(), &d_x);
    ExpectGradientMatches(
        [&](const VecX<double>& p) {
          ConvCache<double> local;
          MatX<double> o;
          conv.Forward(p.data(), x, &o, &local);
          return (o.array() * c.array()).sum();
        },
        params, grad);
    ExpectGradientMatches(
        [&](const VecX<double>& flat) {
          ConvCache<double> local;
          MatX<double> o;
          conv.Forward(params.data(), Eigen::Map<const MatX<double>>(flat.data(), x.rows(), 2), &o,
                       &local);
          return (o.array() * c.array()).sum();
        },
        Eigen::Map<const VecX<double>>(x.data(), x.size()),
        Eigen::Map<const VecX<double>>(d_x.data(), d_x.size()));
  }
}

// one output pixel by hand: a 1-channel 3x3 image, a 2x2 kernel, stride 1
TEST(ConvTest, ForwardByHand) {
  ConvSpec spec{1, 3, 3, 1, 2, 1};
  Conv2d<double> conv(spec);
  VecX<double> params(5);
  params << 1, 2, 3, 4, 0.5;  // W as (ky, kx) = (0,0) (0,1) (1,0) (1,1), then the bias
  MatX<double> x(9, 1);
  x << 1, 2, 3, 4, 5, 6, 7, 8, 9;  // row-major image
  ConvCache<double> cache;
  MatX<double> out;
  conv.Forward(params.data(), x, &out, &cache);
  ASSERT_EQ(out.rows(), 4);
  EXPECT_DOUBLE_EQ(out(0, 0), 1 * 1 + 2 * 2 + 3 * 4 + 4 * 5 + 0.5);
  EXPECT_DOUBLE_EQ(out(3, 0), 1 * 5 + 2 * 6 + 3 * 8 + 4 * 9 + 0.5);
}

TEST(NtXentTest, GradientMatchesCentralDifferences) {
  const MatX<double> z = Gaussian(5, 8, 4);
  MatX<double> d_z;
  double top1 = 0;
  const double loss = NtXentLoss(z, 0.5, &d_z, &top1);
  EXPECT_GT(loss, 0);
  ExpectGradientMatches(
      [&](const VecX<double>& flat) {
        MatX<double> scratch;
        return NtXentLoss(MatX<double>(Eigen::Map<const MatX<double>>(flat.data(), 5, 8)), 0.5,
                          &scratch);
      },
      Eigen::Map<const VecX<double>>(z.data(), z.size()),
      Eigen::Map<const VecX<double>>(d_z.data(), d_z.size()));
}

// identical anchors and positives, far from the rest: the loss is near its floor, top-1 is 1
TEST(NtXentTest, PerfectPairsScoreBest) {
  MatX<double> z = MatX<double>::Zero(4, 8);
  for (int i = 0; i < 4; ++i) z(i, i) = z(i, i + 4) = 1.0;
  MatX<double> d_z;
  double top1 = 0;
  const double good = NtXentLoss(z, 0.1, &d_z, &top1);
  EXPECT_EQ(top1, 1.0);
  const double bad = NtXentLoss(Gaussian(4, 8, 5), 0.1, &d_z);
  EXPECT_LT(good, bad);
}

}  // namespace
}  // namespace clrvis
