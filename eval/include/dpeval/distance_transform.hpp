#pragma once
// Exact Euclidean distance transform on a raster (Felzenszwalb & Huttenlocher 2012, the
// lower envelope of parabolas, one pass per axis), used by the map metrics and crispness.

#include <cstdint>
#include <vector>

namespace dpeval {

// For every cell of a width x height row-major raster, the squared Euclidean distance in cells
// (centre to centre) to the nearest cell whose `mask` value is non-zero; +infinity everywhere
// when no cell is set. Throws std::invalid_argument when mask.size() != width * height.
std::vector<double> SquaredDistanceTransform(const std::vector<std::uint8_t>& mask, int width,
                                             int height);

}  // namespace dpeval
