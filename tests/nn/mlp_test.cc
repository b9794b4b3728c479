#include "common/nn/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/rng/rng.h"
#include "tests/support/gradient_inputs.h"

namespace lcerl::nn {
namespace {

using testing::InitDouble;
using testing::RandomVector;

// L = sum(weights * output): dL/doutput = weights, so any parameter's gradient is checkable by differences.
double Loss(Mlp<double>& mlp, const std::vector<double>& params, const std::vector<double>& input, int rows,
            int stride, const std::vector<double>& weights) {
  const double* out = mlp.Forward(params.data(), input.data(), rows, stride);
  double loss = 0;
  for (size_t k = 0; k < weights.size(); ++k) loss += weights[k] * out[k];
  return loss;
}

void CheckGradients(const MlpShape& shape, int rows, int extra_stride) {
  const int in = shape.input_dim();
  const int stride = in + extra_stride;  // strided input, as the critic's observation columns
  Mlp<double> mlp(shape, rows);
  std::vector<double> params = InitDouble(shape, 7);
  std::vector<double> input = RandomVector(static_cast<size_t>(rows) * stride, 8, 2.0);
  const std::vector<double> weights = RandomVector(static_cast<size_t>(rows) * shape.output_dim(), 9);

  Loss(mlp, params, input, rows, stride, weights);
  std::vector<double> grad(params.size());
  std::vector<double> d_input(static_cast<size_t>(rows) * in);
  mlp.Backward(params.data(), weights.data(), grad.data(), d_input.data(), 0, in, in);

  const double h = 1e-6;
  for (size_t k = 0; k < params.size(); ++k) {
    const double saved = params[k];
    params[k] = saved + h;
    const double plus = Loss(mlp, params, input, rows, stride, weights);
    params[k] = saved - h;
    const double minus = Loss(mlp, params, input, rows, stride, weights);
    params[k] = saved;
    const double numeric = (plus - minus) / (2 * h);
    ASSERT_NEAR(grad[k], numeric, 1e-6 * (1 + std::abs(numeric))) << "param " << k;
  }
  for (int r = 0; r < rows; ++r) {
    for (int i = 0; i < in; ++i) {
      double& x = input[static_cast<size_t>(r) * stride + i];
      const double saved = x;
      x = saved + h;
      const double plus = Loss(mlp, params, input, rows, stride, weights);
      x = saved - h;
      const double minus = Loss(mlp, params, input, rows, stride, weights);
      x = saved;
      const double numeric = (plus - minus) / (2 * h);
      ASSERT_NEAR(d_input[static_cast<size_t>(r) * in + i], numeric, 1e-6 * (1 + std::abs(numeric)))
          << "input " << r << "," << i;
    }
  }
}

TEST(MlpGradientTest, LinearLayer) { CheckGradients(MlpShape{{3, 4}}, 5, 0); }

TEST(MlpGradientTest, ReluHiddenLayers) { CheckGradients(MlpShape{{4, 6, 5, 2}}, 7, 3); }

TEST(MlpGradientTest, TanhScaledOutput) {
  CheckGradients(MlpShape{{3, 8, 2}, OutputActivation::kTanhScaled, 2.5f}, 6, 0);
}

TEST(MlpGradientTest, InputGradientOfAColumnRange) {
  const MlpShape shape{{5, 6, 1}};
  Mlp<double> mlp(shape, 4);
  const std::vector<double> params = InitDouble(shape, 1);
  const std::vector<double> input = RandomVector(4 * 5, 2);
  const std::vector<double> d_out = RandomVector(4, 3);
  mlp.Forward(params.data(), input.data(), 4, 5);
  std::vector<double> full(4 * 5), part(4 * 2);
  mlp.Backward(params.data(), d_out.data(), nullptr, full.data(), 0, 5, 5);
  mlp.Backward(params.data(), d_out.data(), nullptr, part.data(), 3, 2, 2);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 2; ++c) EXPECT_DOUBLE_EQ(part[r * 2 + c], full[r * 5 + 3 + c]);
  }
}

TEST(MlpTest, FloatMatchesDouble) {
  const MlpShape shape = ActorShape(17, 6, 1.0f, {256, 256});
  std::vector<float> pf(ParamCount(shape));
  Rng rng(3);
  InitPyTorchDefault(shape, rng, pf.data());
  const std::vector<double> pd(pf.begin(), pf.end());
  const std::vector<double> xd = RandomVector(32 * 17, 4);
  const std::vector<float> xf(xd.begin(), xd.end());
  Mlp<float> mf(shape, 32);
  Mlp<double> md(shape, 32);
  const float* yf = mf.Forward(pf.data(), xf.data(), 32, 17);
  const double* yd = md.Forward(pd.data(), xd.data(), 32, 17);
  for (int k = 0; k < 32 * 6; ++k) EXPECT_NEAR(yf[k], yd[k], 1e-5);
}

// Mlp<float> runs the AVX-512 kernels (gemm.h) where available, Mlp<double> Eigen: the gradient checks above
// validate the double path, this ties the float path to it, for odd sizes that exercise every edge of the kernels.
void ExpectFloatMatchesDouble(const MlpShape& shape, int rows, int extra_stride) {
  const int in = shape.input_dim(), stride = in + extra_stride;
  std::vector<float> pf(ParamCount(shape));
  Rng rng(3);
  InitPyTorchDefault(shape, rng, pf.data());
  const std::vector<double> pd(pf.begin(), pf.end());
  const std::vector<double> xd = RandomVector(static_cast<size_t>(rows) * stride, 4);
  const std::vector<float> xf(xd.begin(), xd.end());
  const std::vector<double> gd = RandomVector(static_cast<size_t>(rows) * shape.output_dim(), 5);
  const std::vector<float> gf(gd.begin(), gd.end());
  Mlp<float> mf(shape, rows);
  Mlp<double> md(shape, rows);
  const float* yf = mf.Forward(pf.data(), xf.data(), rows, stride);
  const double* yd = md.Forward(pd.data(), xd.data(), rows, stride);
  for (int k = 0; k < rows * shape.output_dim(); ++k) ASSERT_NEAR(yf[k], yd[k], 2e-5) << "output " << k;
  std::vector<float> grad_f(pf.size()), dx_f(static_cast<size_t>(rows) * (in + 1), 7.0f);
  std::vector<double> grad_d(pd.size()), dx_d(static_cast<size_t>(rows) * (in + 1), 7.0);
  // Input gradient of columns [1, in) written with a row stride of in + 1 (the last column must stay untouched).
  mf.Backward(pf.data(), gf.data(), grad_f.data(), dx_f.data(), 1, in - 1, in + 1);
  md.Backward(pd.data(), gd.data(), grad_d.data(), dx_d.data(), 1, in - 1, in + 1);
  for (size_t k = 0; k < grad_f.size(); ++k) ASSERT_NEAR(grad_f[k], grad_d[k], 1e-4 * (1 + std::abs(grad_d[k]))) << k;
  for (size_t k = 0; k < dx_f.size(); ++k) ASSERT_NEAR(dx_f[k], dx_d[k], 1e-4 * (1 + std::abs(dx_d[k]))) << k;
}

TEST(MlpTest, FloatKernelsMatchDoubleOnOddSizes) {
  ExpectFloatMatchesDouble(MlpShape{{23, 256, 256, 1}}, 256, 0);
  ExpectFloatMatchesDouble(MlpShape{{17, 256, 256, 6}, OutputActivation::kTanhScaled, 1.0f}, 128, 6);
  ExpectFloatMatchesDouble(MlpShape{{5, 37, 19, 3}, OutputActivation::kTanhScaled, 0.4f}, 13, 2);
  ExpectFloatMatchesDouble(MlpShape{{393, 40, 17}}, 9, 0);
  ExpectFloatMatchesDouble(MlpShape{{3, 1, 1}}, 1, 0);
}

TEST(FlatParamsTest, LayoutIsWeightsRowMajorThenBias) {
  const MlpShape shape{{2, 3, 1}};
  EXPECT_EQ(ParamCount(shape), 3 * 2 + 3 + 1 * 3 + 1);
  const std::vector<LayerOffsets> offsets = ComputeLayerOffsets(shape);
  ASSERT_EQ(offsets.size(), 2u);
  EXPECT_EQ(offsets[0].weight, 0);
  EXPECT_EQ(offsets[0].bias, 6);
  EXPECT_EQ(offsets[1].weight, 9);
  EXPECT_EQ(offsets[1].bias, 12);
  // W0[o][i] = (o == 1 && i == 0), stored at i * out + o; b0 = 0; W1 = {0, 1, 0}; b1 = 0.5: output = relu(x0) + 0.5.
  std::vector<double> p(13, 0.0);
  p[0 * 3 + 1] = 1.0;
  p[9 + 1] = 1.0;
  p[12] = 0.5;
  Mlp<double> mlp(shape, 2);
  const double x[4] = {3.0, -7.0, -2.0, 5.0};
  const double* y = mlp.Forward(p.data(), x, 2, 2);
  EXPECT_DOUBLE_EQ(y[0], 3.5);
  EXPECT_DOUBLE_EQ(y[1], 0.5);
}

TEST(InitTest, PyTorchDefaultBounds) {
  const MlpShape shape = CriticShape(11, 3, {256, 256});
  std::vector<float> p(ParamCount(shape));
  Rng rng(5);
  InitPyTorchDefault(shape, rng, p.data());
  const std::vector<LayerOffsets> offsets = ComputeLayerOffsets(shape);
  for (int l = 0; l < shape.num_layers(); ++l) {
    const double bound = 1.0 / std::sqrt(shape.sizes[l]);
    const int64_t end = offsets[l].bias + shape.sizes[l + 1];
    double max_abs = 0;
    for (int64_t k = offsets[l].weight; k < end; ++k) max_abs = std::max(max_abs, std::abs(double(p[k])));
    EXPECT_LE(max_abs, bound);
    EXPECT_GT(max_abs, 0.9 * bound);  // fills the range, not a smaller one
  }
  // Same stream, same parameters.
  std::vector<float> q(p.size());
  Rng again(5);
  InitPyTorchDefault(shape, again, q.data());
  EXPECT_EQ(p, q);
}

}  // namespace
}  // namespace lcerl::nn
