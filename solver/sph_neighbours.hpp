#pragma once
// Neighbour search for SPH: a cell list of square cells as wide as the largest support 2 h_max,
// so every neighbour of a point lies in its own cell or the eight around it (Monaghan, Rep. Prog.
// Phys. 68, 1703, 2005, section 7; Hockney & Eastwood's linked cells). A pair (i, j) interacts
// when |x_i - x_j| < 2 max(h_i, h_j), the support of the symmetrised kernel gradient
// (sph_axisymmetric.cpp), so each pair is listed once, i < j. Cost linear in the number of points.
#include <vector>

namespace hvi {

struct SphPairs {
  std::vector<int> i, j;  // i < j

  int size() const { return static_cast<int>(i.size()); }
  void clear() {
    i.clear();
    j.clear();
  }
};

// The cell list's buffers, kept between calls so the search allocates only when the count grows.
struct SphCellList {
  std::vector<int> cell_start, cell_of_point, sorted, cursor;
};

// Every pair of the n points (r, z, h) within 2 max(h_i, h_j), appended to `pairs` (cleared first).
void find_sph_pairs(int n, const double* r, const double* z, const double* h, SphCellList& cells, SphPairs& pairs);

// The same by testing every pair: the reference for the tests.
void find_sph_pairs_brute_force(int n, const double* r, const double* z, const double* h, SphPairs& pairs);

}  // namespace hvi
