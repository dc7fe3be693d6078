#include "engine/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace granlab {

void NeighborList::configure(double length, double radius_max, double skin) {
  length_ = length;
  skin_ = skin;
  cutoff_ = 2.0 * radius_max + skin;
  // Three columns at least, so that a column's left and right neighbours are distinct.
  columns_ = int(std::floor(length / cutoff_));
  if (columns_ < 3) columns_ = 0;  // tiny channel: all pairs
}

void NeighborList::push_pair(std::uint32_t i, std::uint32_t j, double shift_x) {
  // Stored at the lower index so the force loop walks grains in memory order.
  if (i > j) {
    std::swap(i, j);
    shift_x = -shift_x;
  }
  by_grain_[i].push_back(j);
  shift_by_grain_[i].push_back(shift_x);
}

void NeighborList::build(GrainState& s) {
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    double x = std::fmod(s.x[i], length_);
    if (x < 0.0) x += length_;
    if (x >= length_) x = 0.0;  // fmod of a value just below 0 can round to L
    s.x[i] = x;
  }
  by_grain_.resize(n);
  shift_by_grain_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    by_grain_[i].clear();
    shift_by_grain_[i].clear();
  }
  if (columns_ == 0)
    build_all_pairs(s);
  else
    build_columns(s);

  first.assign(n + 1, 0);
  partner.clear();
  shift.clear();
  for (std::size_t i = 0; i < n; ++i) {
    // Ascending partner order: deterministic and cache friendly.
    auto& js = by_grain_[i];
    auto& ss = shift_by_grain_[i];
    std::vector<std::size_t> idx(js.size());
    for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return js[a] < js[b]; });
    for (std::size_t k : idx) {
      partner.push_back(js[k]);
      shift.push_back(ss[k]);
    }
    first[i + 1] = std::uint32_t(partner.size());
  }
  travelled_ = 0.0;
  ++builds_;
}

void NeighborList::build_all_pairs(const GrainState& s) {
  const std::size_t n = s.size();
  const double c2 = cutoff_ * cutoff_;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = i + 1; j < n; ++j) {
      double dx = s.x[i] - s.x[j];
      const double shift_x = -length_ * std::round(dx / length_);
      dx += shift_x;
      const double dy = s.y[i] - s.y[j];
      if (dx * dx + dy * dy < c2) push_pair(i, j, shift_x);
    }
  }
}

void NeighborList::build_columns(const GrainState& s) {
  const std::size_t n = s.size();
  const double width = length_ / columns_;
  // Counting sort by column, then by height within each column.
  std::vector<int> column(n);
  column_start_.assign(columns_ + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    column[i] = std::min(columns_ - 1, int(s.x[i] / width));
    ++column_start_[column[i] + 1];
  }
  for (int c = 0; c < columns_; ++c) column_start_[c + 1] += column_start_[c];
  order_.resize(n);
  std::vector<std::uint32_t> fill(column_start_.begin(), column_start_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) order_[fill[column[i]]++] = i;
  for (int c = 0; c < columns_; ++c)
    std::sort(order_.begin() + column_start_[c], order_.begin() + column_start_[c + 1],
              [&](std::uint32_t a, std::uint32_t b) {
                return s.y[a] < s.y[b] || (s.y[a] == s.y[b] && a < b);
              });

  const double c2 = cutoff_ * cutoff_;
  auto consider = [&](std::uint32_t i, std::uint32_t j, double shift_x) {
    const double dx = s.x[i] - s.x[j] + shift_x;
    const double dy = s.y[i] - s.y[j];
    if (dx * dx + dy * dy < c2) push_pair(i, j, shift_x);
  };
  for (int c = 0; c < columns_; ++c) {
    const std::uint32_t b0 = column_start_[c], b1 = column_start_[c + 1];
    // Same column: each later grain within the cutoff in height.
    for (std::uint32_t a = b0; a < b1; ++a)
      for (std::uint32_t b = a + 1; b < b1 && s.y[order_[b]] - s.y[order_[a]] < cutoff_; ++b)
        consider(order_[a], order_[b], 0.0);
    // Right-hand column (wrapping): a sliding window in height.
    const int r = (c + 1) % columns_;
    const double shift_x = (c + 1 == columns_) ? length_ : 0.0;  // x_i - (x_j + L)
    const std::uint32_t r0 = column_start_[r], r1 = column_start_[r + 1];
    std::uint32_t lo = r0;
    for (std::uint32_t a = b0; a < b1; ++a) {
      const double ya = s.y[order_[a]];
      while (lo < r1 && s.y[order_[lo]] <= ya - cutoff_) ++lo;
      for (std::uint32_t b = lo; b < r1 && s.y[order_[b]] < ya + cutoff_; ++b)
        consider(order_[a], order_[b], -shift_x);
    }
  }
}

}  // namespace granlab
