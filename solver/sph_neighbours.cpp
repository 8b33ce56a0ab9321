#include "sph_neighbours.hpp"

#include <algorithm>
#include <cmath>

#include "sph_kernel.hpp"

namespace hvi {

namespace {
bool within_support(double dr, double dz, double hi, double hj) {
  const double reach = kSphSupport * std::max(hi, hj);
  return dr * dr + dz * dz < reach * reach;
}
}  // namespace

void find_sph_pairs(int n, const double* r, const double* z, const double* h, SphCellList& cells, SphPairs& pairs) {
  pairs.clear();
  if (n < 2) return;
  double r_min = r[0], r_max = r[0], z_min = z[0], z_max = z[0], h_max = h[0];
  for (int p = 1; p < n; ++p) {
    r_min = std::min(r_min, r[p]);
    r_max = std::max(r_max, r[p]);
    z_min = std::min(z_min, z[p]);
    z_max = std::max(z_max, z[p]);
    h_max = std::max(h_max, h[p]);
  }
  const double size = kSphSupport * h_max;
  const int nr = static_cast<int>((r_max - r_min) / size) + 1, nz = static_cast<int>((z_max - z_min) / size) + 1;
  // Counting sort of the points by cell: cell_start[c] .. cell_start[c+1] index `sorted`.
  cells.cell_start.assign(static_cast<std::size_t>(nr) * nz + 1, 0);
  cells.cell_of_point.resize(n);
  cells.sorted.resize(n);
  for (int p = 0; p < n; ++p) {
    const int cr = std::min(nr - 1, static_cast<int>((r[p] - r_min) / size));
    const int cz = std::min(nz - 1, static_cast<int>((z[p] - z_min) / size));
    cells.cell_of_point[p] = cz * nr + cr;
    ++cells.cell_start[cells.cell_of_point[p] + 1];
  }
  for (std::size_t c = 1; c < cells.cell_start.size(); ++c) cells.cell_start[c] += cells.cell_start[c - 1];
  cells.cursor.assign(cells.cell_start.begin(), cells.cell_start.end() - 1);
  for (int p = 0; p < n; ++p) cells.sorted[cells.cursor[cells.cell_of_point[p]]++] = p;
  // Each cell against itself and its four "forward" neighbours (E, NW, N, NE): every pair once.
  const int dr_cell[4] = {1, -1, 0, 1}, dz_cell[4] = {0, 1, 1, 1};
  for (int cz = 0; cz < nz; ++cz) {
    for (int cr = 0; cr < nr; ++cr) {
      const int c = cz * nr + cr;
      const int a0 = cells.cell_start[c], a1 = cells.cell_start[c + 1];
      for (int a = a0; a < a1; ++a) {
        const int p = cells.sorted[a];
        for (int b = a + 1; b < a1; ++b) {
          const int q = cells.sorted[b];
          if (within_support(r[p] - r[q], z[p] - z[q], h[p], h[q])) {
            pairs.i.push_back(std::min(p, q));
            pairs.j.push_back(std::max(p, q));
          }
        }
      }
      for (int k = 0; k < 4; ++k) {
        const int or_ = cr + dr_cell[k], oz = cz + dz_cell[k];
        if (or_ < 0 || or_ >= nr || oz >= nz) continue;
        const int o = oz * nr + or_;
        const int b0 = cells.cell_start[o], b1 = cells.cell_start[o + 1];
        for (int a = a0; a < a1; ++a) {
          const int p = cells.sorted[a];
          for (int b = b0; b < b1; ++b) {
            const int q = cells.sorted[b];
            if (within_support(r[p] - r[q], z[p] - z[q], h[p], h[q])) {
              pairs.i.push_back(std::min(p, q));
              pairs.j.push_back(std::max(p, q));
            }
          }
        }
      }
    }
  }
}

void find_sph_pairs_brute_force(int n, const double* r, const double* z, const double* h, SphPairs& pairs) {
  pairs.clear();
  for (int p = 0; p < n; ++p)
    for (int q = p + 1; q < n; ++q)
      if (within_support(r[p] - r[q], z[p] - z[q], h[p], h[q])) {
        pairs.i.push_back(p);
        pairs.j.push_back(q);
      }
}

}  // namespace hvi
