// Small accessors from flat records to Eigen types, for the inner loops.
#pragma once

#include <span>

#include "adcc/base/types.h"
#include "adcc/scene/flat_layout.h"

namespace adcc::internal {

inline Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Axes(const double* m) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m);
}

inline Vec3 Point(std::span<const flat::Vertex> v, uint32_t i) { return Vec3(v[i].p[0], v[i].p[1], v[i].p[2]); }

}  // namespace adcc::internal
