#pragma once
// Small fixed-size vector and matrix types used throughout deltaplus.
#include <Eigen/Core>
#include <Eigen/Dense>
#include <cstddef>
#include <vector>

namespace dp {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;
template <int D>
using Mat = Eigen::Matrix<double, D, D>;

/// A per-particle vector field stored contiguously (one Eigen vector per particle).
/// Eigen's fixed-size 2- and 4-vectors need aligned storage.
template <int D>
using VecField = std::vector<Vec<D>, Eigen::aligned_allocator<Vec<D>>>;
using ScalarField = std::vector<double>;

}  // namespace dp
