#include "actors/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace clrvis {
namespace {

double PixelStdDev(const Image& image) {
  double sum = 0, sum2 = 0;
  for (uint8_t v : image.rgb) {
    sum += v;
    sum2 += static_cast<double>(v) * v;
  }
  const double n = static_cast<double>(image.rgb.size());
  return std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
}

double MeanAbsDiff(const Image& a, const Image& b) {
  double d = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) d += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return d / static_cast<double>(a.rgb.size());
}

struct Rig {
  std::unique_ptr<Env> env;
  std::unique_ptr<Renderer> renderer;
};

Rig MakeRig(const std::string& name, int size = 100) {
  Rig rig;
  auto env = Env::Create(name);
  EXPECT_TRUE(env.ok()) << env.status().ToString();
  rig.env = std::move(env).value();
  auto renderer = Renderer::Create(rig.env->model(), size, size, rig.env->spec().camera);
  EXPECT_TRUE(renderer.ok()) << renderer.status().ToString();
  rig.renderer = std::move(renderer).value();
  return rig;
}

void Advance(Env* env, int steps, double phase) {
  std::vector<double> action(env->act_dim());
  StepResult r;
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < env->act_dim(); ++i) action[i] = std::sin(phase + 0.3 * t + i);
    ASSERT_TRUE(env->Step(action.data(), &r).ok());
  }
}

class RendererTest : public ::testing::TestWithParam<const char*> {};

// a frame has structure (not one flat colour) and the requested size
TEST_P(RendererTest, FramesAreNotBlank) {
  Rig rig = MakeRig(GetParam());
  ASSERT_TRUE(rig.env->Reset(0).ok());
  Image image;
  ASSERT_TRUE(rig.renderer->Render(rig.env->data(), &image).ok());
  EXPECT_EQ(image.width, 100);
  EXPECT_EQ(image.height, 100);
  ASSERT_EQ(image.rgb.size(), 100u * 100u * 3u);
  EXPECT_GT(PixelStdDev(image), 10.0);
}

// two distinct states render differently
TEST_P(RendererTest, DistinctStatesGiveDistinctFrames) {
  Rig rig = MakeRig(GetParam());
  ASSERT_TRUE(rig.env->Reset(0).ok());
  Image before, after;
  ASSERT_TRUE(rig.renderer->Render(rig.env->data(), &before).ok());
  Advance(rig.env.get(), 30, 0.0);
  ASSERT_TRUE(rig.renderer->Render(rig.env->data(), &after).ok());
  EXPECT_GT(MeanAbsDiff(before, after), 0.5);
}

// the same state renders to the same pixels, twice in one renderer and in a second one
TEST_P(RendererTest, SameStateGivesSameFrame) {
  Rig a = MakeRig(GetParam());
  Rig b = MakeRig(GetParam());
  ASSERT_TRUE(a.env->Reset(4).ok());
  ASSERT_TRUE(b.env->Reset(4).ok());
  Advance(a.env.get(), 12, 1.0);
  Advance(b.env.get(), 12, 1.0);
  Image a1, a2, b1;
  ASSERT_TRUE(a.renderer->Render(a.env->data(), &a1).ok());
  ASSERT_TRUE(b.renderer->Render(b.env->data(), &b1).ok());  // another context in between
  ASSERT_TRUE(a.renderer->Render(a.env->data(), &a2).ok());
  EXPECT_EQ(a1.rgb, a2.rgb);
  EXPECT_EQ(a1.rgb, b1.rgb);
}

INSTANTIATE_TEST_SUITE_P(AllEnvs, RendererTest,
                         ::testing::Values("reacher", "swimmer", "half_cheetah"));

// the PNG a labeler gets decodes to the rendered pixels
TEST(RendererPngTest, PngRoundTripIsLossless) {
  Rig rig = MakeRig("reacher");
  ASSERT_TRUE(rig.env->Reset(0).ok());
  Image image;
  ASSERT_TRUE(rig.renderer->Render(rig.env->data(), &image).ok());
  auto png = EncodePng(image);
  ASSERT_TRUE(png.ok());
  EXPECT_GT(png->size(), 100u);
  EXPECT_LT(png->size(), 30000u);
  auto decoded = DecodePng(*png);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded->rgb, image.rgb);
  EXPECT_FALSE(DecodePng({1, 2, 3}).ok());
}

// in the reacher's label view the fixed target sits in the bottom-left quadrant
TEST(RendererPngTest, ReacherTargetIsBottomLeft) {
  Rig rig = MakeRig("reacher");
  ASSERT_TRUE(rig.env->Reset(0).ok());
  Image image;
  ASSERT_TRUE(rig.renderer->Render(rig.env->data(), &image).ok());
  // the target is the only strongly red object (rgba 0.9 0.2 0.2)
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.at(x, y, 0) > 150 && image.at(x, y, 1) < 90 && image.at(x, y, 2) < 90) {
        sx += x;
        sy += y;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 0);
  EXPECT_LT(sx / n, image.width / 2.0);   // left
  EXPECT_GT(sy / n, image.height / 2.0);  // bottom (rows grow downwards)
}

TEST(RendererPngTest, BadSizeAndCameraAreClearErrors) {
  auto env = Env::Create("reacher");
  ASSERT_TRUE(env.ok());
  EXPECT_EQ(Renderer::Create((*env)->model(), 0, 100, "label").status().code(),
            StatusCode::kInvalidArgument);
  auto no_camera = Renderer::Create((*env)->model(), 100, 100, "nope");
  ASSERT_FALSE(no_camera.ok());
  EXPECT_NE(no_camera.status().message().find("'nope'"), std::string::npos);
}

}  // namespace
}  // namespace clrvis
