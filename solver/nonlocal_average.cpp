#include "nonlocal_average.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace hvi {

namespace {

struct Box {
  double r0, r1, z0, z1;
  double area() const { return (r1 - r0) * (z1 - z0); }
};

// Overlap fraction below which a neighbour is left out: round-off of touching boxes.
constexpr double kNegligibleOverlap = 1e-9;

}  // namespace

NonlocalAverage::NonlocalAverage(const State& s, const std::vector<double>& length_per_part) {
  const ElementStore& elems = s.elems;
  const NodeStore& nodes = s.nodes;
  const int ne = elems.size();
  offset_.assign(ne + 1, 0);
  std::vector<Box> box(ne);
  std::vector<double> rc(ne), zc(ne);
  for (int e = 0; e < ne; ++e) {
    Box b{1e30, -1e30, 1e30, -1e30};
    double r = 0, z = 0;
    for (int n : elems.nodes[e]) {
      b.r0 = std::min(b.r0, nodes.r[n]);
      b.r1 = std::max(b.r1, nodes.r[n]);
      b.z0 = std::min(b.z0, nodes.z[n]);
      b.z1 = std::max(b.z1, nodes.z[n]);
      r += 0.25 * nodes.r[n];
      z += 0.25 * nodes.z[n];
    }
    box[e] = b;
    rc[e] = r;
    zc[e] = z;
  }
  // Per part, a grid of cells of side l; each element is listed in every cell its box covers.
  const int parts = static_cast<int>(length_per_part.size());
  std::vector<std::vector<std::pair<int, double>>> found(ne);
  for (int part = 0; part < parts; ++part) {
    const double l = length_per_part[part];
    if (!(l > 0.0)) continue;
    auto key = [](long i, long j) { return (i << 32) ^ (j & 0xffffffffL); };
    std::unordered_map<long, std::vector<int>> grid;
    for (int e = 0; e < ne; ++e) {
      if (elems.part[e] != part) continue;
      const Box& b = box[e];
      for (long i = std::lround(std::floor(b.r0 / l)); i <= std::lround(std::floor(b.r1 / l)); ++i)
        for (long j = std::lround(std::floor(b.z0 / l)); j <= std::lround(std::floor(b.z1 / l)); ++j)
          grid[key(i, j)].push_back(e);
    }
    std::vector<int> candidates;
    for (int e = 0; e < ne; ++e) {
      if (elems.part[e] != part) continue;
      const Box w{rc[e] - 0.5 * l, rc[e] + 0.5 * l, zc[e] - 0.5 * l, zc[e] + 0.5 * l};
      candidates.clear();
      for (long i = std::lround(std::floor(w.r0 / l)); i <= std::lround(std::floor(w.r1 / l)); ++i)
        for (long j = std::lround(std::floor(w.z0 / l)); j <= std::lround(std::floor(w.z1 / l)); ++j) {
          const auto it = grid.find(key(i, j));
          if (it != grid.end()) candidates.insert(candidates.end(), it->second.begin(), it->second.end());
        }
      std::sort(candidates.begin(), candidates.end());
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
      std::vector<std::pair<int, double>> list;
      for (int other : candidates) {
        const Box& b = box[other];
        const double dr = std::min(w.r1, b.r1) - std::max(w.r0, b.r0);
        const double dz = std::min(w.z1, b.z1) - std::max(w.z0, b.z0);
        if (dr <= 0.0 || dz <= 0.0 || !(b.area() > 0.0)) continue;
        const double fraction = dr * dz / b.area();
        if (other != e && fraction < kNegligibleOverlap) continue;
        list.push_back({other, fraction * elems.volume0[other]});
      }
      // Only itself: the mesh is at least as coarse as l here, the criterion stays local.
      if (list.size() > 1) found[e] = std::move(list);
    }
  }
  for (int e = 0; e < ne; ++e) {
    offset_[e + 1] = offset_[e] + static_cast<int>(found[e].size());
    for (const auto& [other, w] : found[e]) {
      neighbour_.push_back(other);
      weight_.push_back(w);
    }
  }
}

double NonlocalAverage::mean(const std::vector<double>& field, int e) const {
  double sum = 0, weights = 0;
  for (int k = offset_[e]; k < offset_[e + 1]; ++k) {
    sum += weight_[k] * field[neighbour_[k]];
    weights += weight_[k];
  }
  return sum / weights;
}

}  // namespace hvi
