// Hand-drawn and random map snapshots for the exploration tests.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "exploration/navigation_grid.h"

namespace rbpf::exploration::testing {

// A snapshot drawn by hand: '#' occupied, '.' free, ' ' unknown; first string = top row.
inline MapSnapshot Draw(const std::vector<std::string>& rows, double res = 0.05) {
  MapSnapshot m;
  m.resolution = res;
  m.height = static_cast<int>(rows.size());
  m.width = static_cast<int>(rows[0].size());
  m.state.resize(static_cast<size_t>(m.width * m.height));
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c) {
      const char ch = rows[static_cast<size_t>(m.height - 1 - r)][static_cast<size_t>(c)];
      m.state[m.Index(c, r)] = ch == '#'   ? CellState::kOccupied
                               : ch == '.' ? CellState::kFree
                                           : CellState::kUnknown;
    }
  return m;
}

inline MapSnapshot RandomMap(std::mt19937& rng, int w, int h) {
  MapSnapshot m;
  m.width = w;
  m.height = h;
  m.state.resize(static_cast<size_t>(w * h));
  for (auto& s : m.state) {
    const unsigned v = rng() % 10;
    s = v < 1 ? CellState::kOccupied : v < 8 ? CellState::kFree : CellState::kUnknown;
  }
  return m;
}

// `n` points evenly on a circle of `radius` about the origin.
inline std::vector<Eigen::Vector2d> Circle(double radius, int n) {
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < n; ++k)
    points.emplace_back(radius * std::cos(2.0 * M_PI * k / n),
                        radius * std::sin(2.0 * M_PI * k / n));
  return points;
}

}  // namespace rbpf::exploration::testing
