#pragma once
// HDF5 output of one run, with an XDMF sidecar so ParaView opens it (SPEC §7).
// Layout:
//   /mesh/connectivity            (elements x 4, int)   node indices of each quad
//   /mesh/part                    (elements, int)
//   /snapshots/<k>/time           attribute, s
//   /snapshots/<k>/coordinates    (nodes x 2: r, z)  m
//   /snapshots/<k>/velocity       (nodes x 2)        m/s
//   /snapshots/<k>/<element field> (elements)        e.g. pressure_pa, plastic_strain, temperature_k
//   /history/<column>             (samples)          time_s, dt_s, kinetic_j, internal_j, ...
// The file is written under a temporary name and renamed on close, so a crashed run leaves no
// half-written file behind.
#include <memory>
#include <string>
#include <vector>

#include "run_result.hpp"

namespace hvi {

struct NamedField {
  std::string name;
  const double* values;  // one per element
};

struct SnapshotView {
  double time = 0;
  int num_nodes = 0;
  const double* r = nullptr;
  const double* z = nullptr;
  const double* vr = nullptr;
  const double* vz = nullptr;
  int num_elems = 0;
  const int* connectivity = nullptr;  // num_elems x 4
  const int* alive = nullptr;         // 1 for live elements (0 for removed ones), may be null
  std::vector<NamedField> element_fields;
};

class FieldWriter {
 public:
  // Creates `path` (an .h5 file; the sidecar is path with .xdmf). Throws std::runtime_error.
  FieldWriter(std::string path, const int* elem_part, int num_elems);
  ~FieldWriter();
  FieldWriter(const FieldWriter&) = delete;
  FieldWriter& operator=(const FieldWriter&) = delete;

  void write_snapshot(const SnapshotView& view);
  void write_history(const std::vector<HistorySample>& history);
  // Finishes the file, writes the XDMF sidecar and renames both into place.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hvi
