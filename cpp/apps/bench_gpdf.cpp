// C++ timing of the GPDF without the Python layer: the fit against its floor (the
// Cholesky factorisation of the same matrix), and distance + gradient queries.
// bench/bench_gpdf.py compares the same work with JAX.

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "memnav/field/gpdf.hpp"

namespace {

using memnav::PointsXY;

PointsXY ellipse(int n) {
  PointsXY p(n, 2);
  for (int i = 0; i < n; ++i) p.row(i) << 1.5 * std::cos(2 * M_PI * i / n), 0.8 * std::sin(2 * M_PI * i / n);
  return p;
}

template <class F>
double median_us(F&& fn, int repeats) {
  std::vector<double> us(static_cast<std::size_t>(repeats));
  for (auto& t : us) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    t = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }
  std::sort(us.begin(), us.end());
  return us[us.size() / 2];
}

volatile double sink = 0.0;

}  // namespace

int main() {
  std::printf("| n_s | fit [us] | Cholesky alone [us] | fit / Cholesky | query d+g single [us] | query d+g batched [us/query] |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const int n : {50, 100, 200, 400}) {
    const PointsXY pts = ellipse(n);
    const int repeats = n <= 100 ? 4000 : 400;
    const double fit = median_us([&] { sink = memnav::Gpdf(pts).weights()[0]; }, repeats);
    const memnav::Gpdf field(pts);
    Eigen::MatrixXd k(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) k(i, j) = std::exp(-(pts.row(i) - pts.row(j)).norm() / 0.2) + (i == j ? 1e-6 : 0.0);
    const double chol = median_us([&] {
      Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(k);
      sink = llt.matrixL()(0, 0);
    }, repeats);
    PointsXY queries(400, 2);
    for (int i = 0; i < 400; ++i) queries.row(i) << 3.0 * std::cos(0.1 * i), 2.0 * std::sin(0.13 * i);
    const double single = median_us([&] { sink = field.evaluate(memnav::Vec2(2.0, 0.3)).distance; }, 20000);
    Eigen::VectorXd d;
    PointsXY g;
    const double batch = median_us([&] { field.distance_gradient(queries, d, g); sink = d[0]; }, 2000) / 400.0;
    std::printf("| %d | %.1f | %.1f | %.2f | %.3f | %.3f |\n", n, fit, chol, fit / chol, single, batch);
  }
  return 0;
}
