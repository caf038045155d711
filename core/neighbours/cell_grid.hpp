#pragma once
// Cell-linked list over a fixed box (the case's domain), rebuilt every step by a counting
// sort. Cells are at least one kernel support wide, so the neighbours of a point lie in
// its own cell and the 3^D cells around it. Along a periodic axis the cells wrap, and the
// image shift (+-L) is applied per visited cell, not per pair: a non-periodic case pays
// nothing for the feature, and a periodic one no branch in the pair loop.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/vec.hpp"

namespace liqsph {

template <int D>
class CellGrid {
 public:
  using V = Vec<D>;

  // Throws std::invalid_argument when a periodic axis holds fewer than 3 cells (the
  // minimum-image convention would then see a neighbour twice).
  void configure(const V& lo, const V& hi, double min_cell_size, std::array<bool, 3> periodic) {
    lo_ = lo;
    length_ = hi - lo;
    std::size_t total = 1;
    for (int d = 0; d < D; ++d) {
      periodic_[d] = periodic[d];
      n_[d] = std::max(1, static_cast<int>(std::floor(length_[d] / min_cell_size)));
      if (periodic_[d] && n_[d] < 3)
        throw std::invalid_argument("periodic axis " + std::to_string(d) +
                                    " is shorter than 3 kernel supports");
      inv_cell_[d] = n_[d] / length_[d];
      stride_[d] = static_cast<int>(total);
      total *= static_cast<std::size_t>(n_[d]);
    }
    cell_start_.assign(total + 1, 0);
  }

  std::size_t cell_count() const { return cell_start_.size() - 1; }
  int cells_along(int d) const { return n_[d]; }

  // Cell coordinates of a point; points outside the box are clamped into the border cells
  // (the stability monitor reports them as having left the domain).
  std::array<int, D> cell_of(const V& x) const {
    std::array<int, D> c{};
    for (int d = 0; d < D; ++d) {
      int k = static_cast<int>(std::floor((x[d] - lo_[d]) * inv_cell_[d]));
      c[d] = k < 0 ? 0 : (k >= n_[d] ? n_[d] - 1 : k);
    }
    return c;
  }
  std::uint32_t linear(const std::array<int, D>& c) const {
    std::uint32_t k = 0;
    for (int d = 0; d < D; ++d) k += static_cast<std::uint32_t>(c[d] * stride_[d]);
    return k;
  }

  void build(const std::vector<V>& x) {
    const std::size_t n = x.size();
    cell_id_.resize(n);
    sorted_.resize(n);
    std::fill(cell_start_.begin(), cell_start_.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) {
      cell_id_[i] = linear(cell_of(x[i]));
      ++cell_start_[cell_id_[i] + 1];
    }
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[cursor_[cell_id_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Particle indices in cell order: the permutation that reorders storage by cell.
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }

  // Calls f(j, x_ij, r2) for every particle j with |x_i - x_j|^2 < radius2 (self included),
  // where x_ij = x_i - x_j is the minimum-image separation. The cells of one row along x
  // are consecutive in the sorted order, so each row of the 3^D block is one contiguous
  // run of particles (plus one wrapped cell at a periodic x boundary).
  template <class F>
  void for_each_neighbour(const V& xi, double radius2, const std::vector<V>& x, F&& f) const {
    const auto ci = cell_of(xi);
    auto scan = [&](std::uint32_t first_cell, std::uint32_t last_cell, const V& shift) {
      const std::uint32_t end = cell_start_[last_cell + 1];
      for (std::uint32_t k = cell_start_[first_cell]; k < end; ++k) {
        const std::uint32_t j = sorted_[k];
        const V xij = xi - (x[j] + shift);
        const double r2 = xij.squaredNorm();
        if (r2 < radius2) f(j, xij, r2);
      }
    };
    // offsets along the outer axes 1..D-1
    std::array<int, D> off{};
    for (int d = 1; d < D; ++d) off[d] = -1;
    const int x_lo = std::max(ci[0] - 1, 0), x_hi = std::min(ci[0] + 1, n_[0] - 1);
    const bool wrap_lo = periodic_[0] && ci[0] - 1 < 0, wrap_hi = periodic_[0] && ci[0] + 1 >= n_[0];
    while (true) {
      std::array<int, D> c{};
      V shift = V::Zero();
      bool inside = true;
      for (int d = 1; d < D; ++d) {
        int k = ci[d] + off[d];
        if (k < 0 || k >= n_[d]) {
          if (!periodic_[d]) { inside = false; break; }
          // x_j seen through the boundary: its image sits one period beyond.
          shift[d] = k < 0 ? -length_[d] : length_[d];
          k = k < 0 ? k + n_[d] : k - n_[d];
        }
        c[d] = k;
      }
      if (inside) {
        c[0] = x_lo;
        const std::uint32_t row = linear(c);
        scan(row, row + static_cast<std::uint32_t>(x_hi - x_lo), shift);
        if (wrap_lo) {
          V s = shift;
          s[0] = -length_[0];
          const std::uint32_t cell = row + static_cast<std::uint32_t>(n_[0] - 1 - x_lo);
          scan(cell, cell, s);
        }
        if (wrap_hi) {
          V s = shift;
          s[0] = length_[0];
          const std::uint32_t cell = row - static_cast<std::uint32_t>(x_lo);
          scan(cell, cell, s);
        }
      }
      int d = 1;
      while (d < D && ++off[d] > 1) off[d++] = -1;
      if (d >= D) break;
    }
  }

 private:
  V lo_ = V::Zero(), length_ = V::Ones(), inv_cell_ = V::Ones();
  std::array<int, D> n_{}, stride_{};
  std::array<bool, D> periodic_{};
  std::vector<std::uint32_t> cell_start_, cursor_, cell_id_, sorted_;
};

}  // namespace liqsph
