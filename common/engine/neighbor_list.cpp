#include "engine/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace granlab {

void NeighborList::configure(double length, double radius_max, double skin,
                             const BottomGeometry& bottom) {
  length_ = length;
  skin_ = skin;
  cutoff_ = 2.0 * radius_max + skin;
  bottom_ = bottom;
  // Three columns at least, so that a column's left and right neighbours are distinct.
  columns_ = int(std::floor(length / cutoff_));
  if (columns_ < 3) columns_ = 0;
}

void NeighborList::build(const GrainState& s) {
  collect_pairs(s);
  collect_bottom(s);
  index_starts(bottom_i, s.size(), bottom_start);  // pair_start comes with the pairs' sort
  coordinate_max_ = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    coordinate_max_ = std::max({coordinate_max_, std::fabs(s.x[i]), std::fabs(s.y[i])});
  travelled_ = 0.0;
  ++builds_;
}

void NeighborList::index_starts(const std::vector<std::uint32_t>& first, std::size_t n,
                                std::vector<std::uint32_t>& start) {
  start.assign(n + 1, 0);
  for (std::uint32_t g : first) ++start[g + 1];  // `first` is sorted by grain
  for (std::size_t g = 0; g < n; ++g) start[g + 1] += start[g];
}

void NeighborList::collect_pairs(const GrainState& s) {
  const std::size_t n = s.size();
  candidates_.clear();
  // The nearest image; unique because the cutoff is below L / 3 (or the channel is tiny and
  // the scene validator guarantees L >= 3 d_max > 2 cutoff).
  auto consider = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t i = std::min(a, b), j = std::max(a, b);
    const double raw = s.x[i] - s.x[j];
    const double image = -std::round(raw / length_);  // (-k) L is bitwise -(k L)
    const double dx = raw + image * length_, dy = s.y[i] - s.y[j];
    const double reach = s.radius[i] + s.radius[j] + skin_;  // this pair's own cutoff
    if (dx * dx + dy * dy < reach * reach)
      candidates_.push_back({std::uint64_t(i) << 32 | j, std::int8_t(image)});
  };

  if (columns_ == 0) {
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j) consider(i, j);
  } else {
    // Counting sort into columns of the wrapped positions, then by height in each column.
    wrapped_x_.resize(n);
    const double width = length_ / columns_;
    column_start_.assign(columns_ + 1, 0);
    std::vector<int> column(n);
    for (std::size_t i = 0; i < n; ++i) {
      double x = std::fmod(s.x[i], length_);
      if (x < 0.0) x += length_;
      column[i] = std::clamp(int(x / width), 0, columns_ - 1);
      ++column_start_[column[i] + 1];
    }
    for (int c = 0; c < columns_; ++c) column_start_[c + 1] += column_start_[c];
    order_.resize(n);
    std::vector<std::uint32_t> fill(column_start_.begin(), column_start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i) order_[fill[column[i]]++] = i;
    auto by_height = [&](std::uint32_t a, std::uint32_t b) {
      return s.y[a] < s.y[b] || (s.y[a] == s.y[b] && a < b);
    };
    for (int c = 0; c < columns_; ++c)
      std::sort(order_.begin() + column_start_[c], order_.begin() + column_start_[c + 1],
                by_height);

    for (int c = 0; c < columns_; ++c) {
      const std::uint32_t b0 = column_start_[c], b1 = column_start_[c + 1];
      for (std::uint32_t a = b0; a < b1; ++a)  // same column
        for (std::uint32_t b = a + 1; b < b1 && s.y[order_[b]] - s.y[order_[a]] < cutoff_; ++b)
          consider(order_[a], order_[b]);
      const int r = (c + 1) % columns_;  // the column to the right, wrapping
      const std::uint32_t r0 = column_start_[r], r1 = column_start_[r + 1];
      std::uint32_t lo = r0;
      for (std::uint32_t a = b0; a < b1; ++a) {
        const double ya = s.y[order_[a]];
        while (lo < r1 && s.y[order_[lo]] <= ya - cutoff_) ++lo;
        for (std::uint32_t b = lo; b < r1 && s.y[order_[b]] < ya + cutoff_; ++b)
          consider(order_[a], order_[b]);
      }
    }
  }
  // Counting sort by i, then each grain's few partners by j: the (i, j) order of a full sort in
  // linear time: a comparison sort's share of a step grows with the layer (docs/PERFORMANCE.md).
  const std::size_t m = candidates_.size();
  pair_start.assign(n + 1, 0);
  for (const Candidate& c : candidates_) ++pair_start[(c.key >> 32) + 1];
  for (std::size_t g = 0; g < n; ++g) pair_start[g + 1] += pair_start[g];
  pair_i.resize(m);
  pair_j.resize(m);
  pair_image.resize(m);
  fill_.assign(pair_start.begin(), pair_start.end() - 1);
  for (const Candidate& c : candidates_) {
    const std::uint32_t i = std::uint32_t(c.key >> 32), k = fill_[i]++;
    pair_i[k] = i;
    pair_j[k] = std::uint32_t(c.key & 0xffffffffu);
    pair_image[k] = c.image;
  }
  for (std::size_t g = 0; g < n; ++g)  // insertion sort: a grain has a handful of partners
    for (std::uint32_t k = pair_start[g] + 1; k < pair_start[g + 1]; ++k)
      for (std::uint32_t q = k; q > pair_start[g] && pair_j[q - 1] > pair_j[q]; --q) {
        std::swap(pair_j[q - 1], pair_j[q]);
        std::swap(pair_image[q - 1], pair_image[q]);
      }
}

void NeighborList::collect_bottom(const GrainState& s) {
  bottom_i.clear();
  bottom_x.clear();
  bottom_sphere.clear();
  const std::size_t n = s.size();
  if (bottom_.kind == BottomKind::flat) {
    for (std::uint32_t i = 0; i < n; ++i)
      if (s.y[i] < s.radius[i] + skin_) bottom_i.push_back(i);
    bottom_sphere.assign(bottom_i.size(), 0);
  } else if (bottom_.kind == BottomKind::glued_row) {
    const auto spheres = std::int64_t(std::llround(length_ / bottom_.spacing));
    for (std::uint32_t i = 0; i < n; ++i) {
      const double reach = s.radius[i] + bottom_.radius + skin_;
      if (s.y[i] >= reach) continue;
      const double k_lo = std::ceil((s.x[i] - reach) / bottom_.spacing - 0.5);
      const double k_hi = std::floor((s.x[i] + reach) / bottom_.spacing - 0.5);
      for (double k = k_lo; k <= k_hi; k += 1.0) {
        const double cx = (k + 0.5) * bottom_.spacing;
        const double dx = s.x[i] - cx;
        if (dx * dx + s.y[i] * s.y[i] < reach * reach) {
          bottom_i.push_back(i);
          bottom_x.push_back(cx);
          const std::int64_t m = std::int64_t(k) % spheres;
          bottom_sphere.push_back(std::uint32_t(m < 0 ? m + spheres : m));
        }
      }
    }
  }
}

}  // namespace granlab
