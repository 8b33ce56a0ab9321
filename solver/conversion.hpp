#pragma once
// Element-to-particle conversion (SPEC §1): failed elements leave the mesh as particles. The one
// place that touches both the element and the particle store.
#include <cstdint>
#include <vector>

#include "scene.hpp"
#include "state.hpp"

namespace hvi {

// Why an element is converted: a failure criterion, one of the safeguards that keep the mesh
// integrable (issue 6: conversion rather than a crash), or a caller's request.
enum class ConversionCause : std::uint8_t {
  failure_criterion,  // Cockcroft–Latham or temperature (the FailureMode says which)
  folded,  // a corner folded: the element cannot be integrated
  crushed,  // lost more than a quarter of its volume in one step
  small_step,  // its own step fell below solver.erosion_dt_ratio of the first
  no_sound_speed,  // the EOS tangent went negative
  requested,  // convert_elements()
};

// The elements that failed during an element update, converted after it.
class FailedElements {
 public:
  void add(int element, FailureMode mode, ConversionCause cause, double damage = 0.0) {
    entries_.push_back({element, mode, cause, damage});
  }
  bool empty() const { return entries_.empty(); }
  void clear() { entries_.clear(); }

  struct Entry {
    int element;
    FailureMode mode;
    ConversionCause cause;
    // The element's damage as the failure check read it (regularised over the material length;
    // failure_check.hpp), which an SPH particle made of it continues; 0 where no check ran.
    double damage;
  };
  const std::vector<Entry>& entries() const { return entries_; }
  // The failure check's value for an entry a safeguard listed before it ran.
  void set_damage(std::size_t entry, double damage) { entries_[entry].damage = damage; }

 private:
  std::vector<Entry> entries_;
};

struct ConversionParams {
  int split = 1;  // particles per element along each of r and z (solver.particles_per_element = split^2)
  bool sph = false;  // solver.particle_kind "sph": each particle also gets its element's SPH state
  static ConversionParams from(const SolverSpec& solver);
};

// Converts the listed elements (those still alive), then clears the list. Mass and momentum are
// conserved exactly; the kinetic energy the node shares had beyond that of their mean velocity is
// booked as eroded; the contact surfaces are rebuilt.
void convert_failed_elements(State& s, const ConversionParams& params, FailedElements& failed);

// Converts the given live elements now, as if they had failed by distortion (a fragment built by
// hand, a conservation check).
void convert_elements(State& s, const ConversionParams& params, const std::vector<int>& elements);

}  // namespace hvi
