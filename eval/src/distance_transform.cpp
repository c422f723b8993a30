#include "dpeval/distance_transform.hpp"

#include <limits>
#include <stdexcept>

namespace dpeval {
namespace {

// Stands in for infinity inside the passes, so that differences stay finite.
constexpr double kFar = 1e20;

// One dimension of Felzenszwalb & Huttenlocher: d[q] = min_p (q - p)^2 + f[p] for n samples,
// read and written with `stride`. v, z and scratch are work arrays of size >= n (+1 for z).
void Transform1D(double* data, int n, int stride, std::vector<int>& v, std::vector<double>& z,
                 std::vector<double>& f) {
  for (int q = 0; q < n; ++q) f[q] = data[static_cast<std::ptrdiff_t>(q) * stride];
  int k = 0;
  v[0] = 0;
  z[0] = -kFar;
  z[1] = kFar;
  for (int q = 1; q < n; ++q) {
    const double fq = f[q] + static_cast<double>(q) * q;
    double s = 0.0;
    while (true) {
      const int p = v[k];
      s = (fq - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    if (s <= z[k]) {  // k == 0 and the new parabola hides the first one entirely
      v[0] = q;
      z[0] = -kFar;
      z[1] = kFar;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kFar;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = q - v[k];
    data[static_cast<std::ptrdiff_t>(q) * stride] = d * d + f[v[k]];
  }
}

}  // namespace

std::vector<double> SquaredDistanceTransform(const std::vector<std::uint8_t>& mask, int width,
                                             int height) {
  if (width < 0 || height < 0 ||
      mask.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("SquaredDistanceTransform: mask size is not width * height");
  }
  std::vector<double> d(mask.size());
  bool any = false;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    d[i] = mask[i] != 0 ? 0.0 : kFar;
    any = any || mask[i] != 0;
  }
  if (!any) {
    std::fill(d.begin(), d.end(), std::numeric_limits<double>::infinity());
    return d;
  }
  const int longest = std::max(width, height);
  std::vector<int> v(longest + 1);
  std::vector<double> z(longest + 2);
  std::vector<double> f(longest + 1);
  for (int col = 0; col < width; ++col) Transform1D(d.data() + col, height, width, v, z, f);
  for (int row = 0; row < height; ++row) {
    Transform1D(d.data() + static_cast<std::ptrdiff_t>(row) * width, width, 1, v, z, f);
  }
  return d;
}

}  // namespace dpeval
