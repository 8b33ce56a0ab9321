#include "run_cost.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>

#include "axisymmetric_quad.hpp"
#include "bisection.hpp"
#include "hexahedron.hpp"
#include "mesher.hpp"
#include "part_mesh_rules.hpp"
#include "part_model.hpp"
#include "printf_string.hpp"
#include "scene_3d.hpp"
#include "scene_io.hpp"
#include "sound_speed.hpp"

namespace hvi {
namespace {

using nlohmann::json;

// Peak resident memory, measured with /usr/bin/time -v on `hvi run` (docs/scene-format.md, "Cost"):
// the binary and its libraries with a small run (14-15 MB); then per element, its nodes, state,
// contact and history included (0.41 kB on meshes of 0.03-0.06 mm with the non-local average off).
constexpr double base_bytes = 16e6;
constexpr double bytes_per_element = 450;
// The non-local average's neighbour lists at their peak, while built (nonlocal_average.cpp: a pair
// per neighbour, then the CSR arrays): 43-46 bytes per neighbour measured at l/h = 4, 6.25 and 8.
constexpr double bytes_per_neighbour = 48;
// A converted element's particles: the particle store's fields and their contact lists, with the
// vectors' growth (not measured apart: below the noise of the runs above).
constexpr double bytes_per_particle = 200;
// An SPH particle (axisymmetric only) adds its material state, its share of the SPH workspace and
// its pair list: 4-1283 at 0.125 mm to 8 us (4688 elements, 3466 particles) peaked at 21.3 MB with
// SPH and 17.9 MB with DES, about 1.0 kB more a particle.
constexpr double bytes_per_sph_particle = 1200;

// The butterfly sphere has 2 n^2 + 4 n m quads with m proportional to n (mesher.cpp), and its
// smallest quad shrinks as 1 / n: a sphere of up to this many block cells is meshed for real (a
// few thousand quads), a larger one is this one scaled.
constexpr int reference_sphere_cells = 64;

struct PartMesh {
  double elements = 0, nodes = 0;
  double min_length = 0;  // the smallest quad_length (area / longest diagonal)
  double size = 0;  // the nominal element edge, against the regularisation length
};

double rectangle_length(double width, double height) { return width * height / std::hypot(width, height); }

PartMesh sphere_mesh(double diameter, double size) {
  const double n = std::max(2.0, std::round(std::numbers::pi * 0.5 * diameter / (4.0 * size)));
  const double n_ref = std::min(n, static_cast<double>(reference_sphere_cells));
  Mesh mesh;
  add_sphere(mesh, 0, diameter, 0.0, std::numbers::pi * 0.5 * diameter / (4.0 * n_ref));
  double min_length = std::numeric_limits<double>::infinity();
  for (int e = 0; e < mesh.num_elems(); ++e) {
    double r[4], z[4];
    for (int k = 0; k < 4; ++k) {
      r[k] = mesh.r[mesh.quads[e][k]];
      z[k] = mesh.z[mesh.quads[e][k]];
    }
    min_length = std::min(min_length, quad_length(r, z, quad_area(mesh, e)));
  }
  const double scale = n / n_ref;
  return {mesh.num_elems() * scale * scale, mesh.num_nodes() * scale * scale, min_length / scale, size};
}

// The number of graded cells of widths min(size q^k, cap), k = 1, 2, ..., that first cover `length`
// (plate_radial_nodes in mesher.cpp, counted at q = growth), in closed form.
double graded_cells(double length, double size, double q, double cap) {
  if (q <= 1.0 || size * q >= cap) return std::ceil(length / std::min(size * q, cap));
  const double uncapped = std::floor(std::log(cap / size) / std::log(q));  // widths below the cap
  const double uncapped_length = size * q * (std::pow(q, uncapped) - 1.0) / (q - 1.0);
  if (uncapped_length >= length) return std::ceil(std::log1p(length * (q - 1.0) / (size * q)) / std::log(q));
  return uncapped + std::ceil((length - uncapped_length) / cap);
}

PartMesh plate_mesh(const PartSpec& p, const MeshSpec& spec, double fine_radius) {
  const double size = spec.size;
  const double fine_end = fine_radius > 0 ? std::min(fine_radius, p.radius) : p.radius;
  const double tol = 1e-9 * p.radius;
  const double fine_cells = std::round(fine_end / size);
  double cols = 0, fine_width = size;
  if (fine_end >= p.radius - tol || fine_cells * size >= p.radius - tol) {
    cols = std::max(1.0, std::round(p.radius / size));
    fine_width = p.radius / cols;
  } else {
    const double nf = std::max(1.0, fine_cells);
    cols = nf + graded_cells(p.radius - nf * size, size, spec.growth, std::max(spec.max_size, size));
  }
  const double rows = std::max(1.0, std::round(p.thickness / size));
  return {cols * rows, (cols + 1) * (rows + 1), rectangle_length(fine_width, p.thickness / rows), size};
}

PartMesh block_mesh(const PartSpec& p) {
  const double w = (p.r_max - p.r_min) / p.cells_r, h = (p.z_max - p.z_min) / p.cells_z;
  return {static_cast<double>(p.cells_r) * p.cells_z, (p.cells_r + 1.0) * (p.cells_z + 1.0), rectangle_length(w, h),
          std::max(w, h)};
}

// The parts' meshes as build_mesh makes them (same fine zone and sphere size rules).
std::vector<PartMesh> part_meshes(const Scene& scene) {
  const double sphere_size = sphere_mesh_size(scene.mesh);
  std::vector<PartMesh> meshes;
  for (const PartSpec& p : scene.parts) {
    switch (p.shape) {
      case Shape::sphere: meshes.push_back(sphere_mesh(p.diameter, sphere_size)); break;
      case Shape::plate:
        meshes.push_back(plate_mesh(p, plate_mesh_spec(scene.mesh, p), plate_fine_radius(scene, p)));
        break;
      case Shape::block: meshes.push_back(block_mesh(p)); break;
    }
  }
  return meshes;
}

// The 3D formulation (issue 15) meshes the same parts in hexahedra (scene_3d.hpp). Its mesh is
// built and counted, each part's smallest hex_length taken as the 2D path takes quad_length; a
// hexahedron's memory, measured as above on Whipple quarter models at 1 / 0.5 / 0.25 mm (2.4k to
// 72k hexahedra: 17.6 / 29.0 / 106.5 MB), is 1.3 kB with its nodes and the non-local lists at
// l / h = 1. A scene is meshed only when an over-estimate of its hexahedra from the 2D mesh (each
// quad revolved through the model's angle in cells of its part's size) stays below
// most_hexes_meshed; beyond it the over-estimate is the count, which any budget refuses.
constexpr double bytes_per_hex = 1300;
// A hexahedron's step costs about four quads' (0.95-1.45 us against 0.3 us per element-step on this
// machine, docs/solver.md "3D formulation"): the work counts it so, so that a budget in
// element-steps means the same time for both formulations.
constexpr double hex_step_weight = 4.0;
constexpr double most_hexes_meshed = 2e7;

std::vector<PartMesh> part_meshes_3d(const Scene& scene, const std::vector<PartMesh>& meshes_2d) {
  const double angle = full_body_factor_3d(scene) == 4.0 ? 0.5 * std::numbers::pi : std::numbers::pi;
  double bound = 0;
  for (std::size_t k = 0; k < meshes_2d.size(); ++k) {
    const PartSpec& p = scene.parts[k];
    const double radius = p.shape == Shape::sphere ? 0.5 * p.diameter : p.radius;
    bound += meshes_2d[k].elements * (angle * radius / meshes_2d[k].size + 2.0);
  }
  if (bound > most_hexes_meshed) {
    std::vector<PartMesh> rough = meshes_2d;
    for (std::size_t k = 0; k < rough.size(); ++k) {
      const double radius =
          scene.parts[k].shape == Shape::sphere ? 0.5 * scene.parts[k].diameter : scene.parts[k].radius;
      const double revolved = angle * radius / rough[k].size + 2.0;
      rough[k].elements *= revolved;
      rough[k].nodes *= revolved;
    }
    return rough;
  }
  const Scene3 s3 = scene_3d(scene);
  std::vector<PartMesh> meshes(scene.parts.size());
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    meshes[k].size = meshes_2d[k].size;
    meshes[k].min_length = std::numeric_limits<double>::infinity();
  }
  for (int n = 0; n < s3.mesh.num_nodes(); ++n) meshes[s3.mesh.node_part[n]].nodes += 1;
  for (int e = 0; e < s3.mesh.num_elems(); ++e) {
    double x[8], y[8], z[8];
    for (int i = 0; i < 8; ++i) {
      const int n = s3.mesh.hexes[e][i];
      x[i] = s3.mesh.x[n];
      y[i] = s3.mesh.y[n];
      z[i] = s3.mesh.z[n];
    }
    PartMesh& m = meshes[s3.mesh.elem_part[e]];
    m.elements += 1;
    m.min_length = std::min(m.min_length, hex_length(x, y, z, hex_geometry(x, y, z).volume));
  }
  return meshes;
}

std::string bytes_text(double bytes) {
  return bytes >= 1e9 ? printf_string("%.3g GB", bytes / 1e9) : printf_string("%.3g MB", bytes / 1e6);
}

// Runs one velocity's search can make (bisection.hpp, "Cost"): the probe, at most
// 1 + ceil(log2(ln D / ln g + 1)) for an estimate off by D <= d_hi / d_lo, then the bisection of
// the edge, at most floor(log2(width / tolerance)) + 1; never above max_runs.
double search_runs_bound(const CampaignSpec& spec) {
  const BisectionParams p;
  const double off_by = spec.d_hi_mm / spec.d_lo_mm;
  const double probe = 1.0 + std::ceil(std::log2(std::log(off_by) / std::log(p.probe_growth) + 1.0));
  const double bisect = std::floor(std::log2((spec.d_hi_mm - spec.d_lo_mm) / spec.tolerance_mm)) + 1.0;
  return std::min(probe + bisect, static_cast<double>(p.max_runs));
}

// A shield run's ordinary span: the stock scenes' 30-60 us after impact and a Whipple's transit.
constexpr double ordinary_span_s = 100e-6;

// True when the run would be within `budget` over an ordinary span: its end time, not its mesh,
// makes it too much.
bool span_is_the_cause(const RunCost& cost, double budget) {
  return cost.span_s > ordinary_span_s && cost.element_steps * ordinary_span_s / cost.span_s <= budget;
}

// A run whose element-steps exceed the per-run budget, told of as `subject` ("the run's
// estimate"): the field to change is the span where the span is what makes it too much, else the
// mesh.
std::optional<ConfigError> run_steps_over_budget(const RunCost& run, const CostBudget& budget,
                                                 const std::string& subject, const char* span_field,
                                                 const char* mesh_field) {
  if (run.element_steps <= budget.max_run_element_steps) return std::nullopt;
  return ConfigError(span_is_the_cause(run, budget.max_run_element_steps) ? span_field : mesh_field,
                     subject + ", " + describe(run) + ", exceeds this server's " +
                         printf_string("%.3g", budget.max_run_element_steps) +
                         " element-steps per run (--max-run-cost)");
}

}  // namespace

RunCost estimate_run_cost(const Scene& scene) {
  RunCost cost;
  const bool solid = scene.formulation == Formulation::three_d;
  const std::vector<PartMesh> meshes = solid ? part_meshes_3d(scene, part_meshes(scene)) : part_meshes(scene);
  const std::vector<PartModel> models = part_models(scene);
  const double q1 = scene.solver.bulk_viscosity_linear;
  double dt = std::numeric_limits<double>::infinity();
  double slowest_sound = std::numeric_limits<double>::infinity(), fastest_part = 0;
  double neighbour_bytes = 0;
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    const PartMesh& m = meshes[k];
    cost.elements += m.elements;
    cost.nodes += m.nodes;
    // element_time_step at rest (artificial_viscosity.hpp): L / (Q + sqrt(Q^2 + c^2)), Q = q1 c.
    const double c = reference_sound_speed(models[k]);
    dt = std::min(dt, scene.solver.cfl_safety * m.min_length / (c * (q1 + std::sqrt(q1 * q1 + 1.0))));
    slowest_sound = std::min(slowest_sound, c);
    fastest_part = std::max(fastest_part, std::hypot(scene.parts[k].velocity_r, scene.parts[k].velocity_z));
    const double l = models[k].regularisation_length;
    // In 3D the lists at l / h = 1 are in bytes_per_hex; past it they grow as (1 + l / h)^3.
    if (l > m.size)
      neighbour_bytes += m.elements * bytes_per_neighbour *
                         (solid ? std::pow(1.0 + l / m.size, 3) - 8.0 : std::pow(1.0 + l / m.size, 2));
  }
  cost.particles_bound = cost.elements * scene.solver.particles_per_element;
  cost.first_dt_s = dt;
  const PartSpec* sphere = nullptr;
  for (const PartSpec& p : scene.parts)
    if (p.shape == Shape::sphere && !sphere) sphere = &p;
  const double start = scene.time.relative_to_impact && sphere && sphere->velocity_z != 0
                           ? -scene.projectile_gap / std::abs(sphere->velocity_z)
                           : 0.0;
  cost.span_s = scene.time.end - start;
  const double slowdown = 1.0 + impact_step_slowdown * fastest_part / slowest_sound;
  cost.steps = std::min(std::ceil(cost.span_s / dt * slowdown), static_cast<double>(scene.solver.max_steps));
  cost.element_steps = cost.elements * cost.steps * (solid ? hex_step_weight : 1.0);
  cost.memory_bytes =
      base_bytes + cost.elements * (solid ? bytes_per_hex : bytes_per_element) + neighbour_bytes +
      cost.particles_bound *
          (!solid && scene.solver.particle_kind == ParticleKind::sph ? bytes_per_sph_particle : bytes_per_particle);
  return cost;
}

CampaignCost estimate_campaign_cost(const CampaignSpec& spec) {
  CampaignCost cost;
  const double runs = search_runs_bound(spec) + (spec.mesh_check ? 2.0 : 0.0) +
                      (spec.transition_scan ? spec.transition_scan->points : 0.0);
  const std::string name = spec.shield.value("name", spec.name);
  for (const double v : spec.velocities_km_s) {
    // The projectile's mesh follows its diameter (mesh_rule.hpp): more elements at the top of the
    // bracket, a shorter step at the bottom; the costliest of the ends and their geometric middle.
    double velocity_element_steps = 0;
    for (const double d : {spec.d_lo_mm, std::sqrt(spec.d_lo_mm * spec.d_hi_mm), spec.d_hi_mm}) {
      const RunCost run = estimate_run_cost(scene_from_json(campaign_run_scene(spec, v, d), name));
      velocity_element_steps = std::max(velocity_element_steps, run.element_steps);
      cost.run_memory_bytes = std::max(cost.run_memory_bytes, run.memory_bytes);
      if (run.element_steps > cost.costliest_run.element_steps) cost.costliest_run = run;
    }
    cost.element_steps += runs * velocity_element_steps;
    cost.runs_bound += runs;
  }
  return cost;
}

std::optional<ConfigError> over_budget(const RunCost& cost, const CostBudget& budget) {
  if (cost.memory_bytes > budget.max_run_memory_bytes)
    return ConfigError("mesh.size_mm", "the run's estimate, " + describe(cost) + ", exceeds this server's " +
                                           bytes_text(budget.max_run_memory_bytes) +
                                           " of memory per run (--max-run-memory-mb)");
  return run_steps_over_budget(cost, budget, "the run's estimate", "time.end_us", "mesh.size_mm");
}

std::optional<ConfigError> over_budget(const CampaignCost& cost, const CostBudget& budget) {
  const RunCost& run = cost.costliest_run;
  if (cost.run_memory_bytes > budget.max_run_memory_bytes)
    return ConfigError("shield_mesh_mm", "the campaign's largest run needs about " + bytes_text(cost.run_memory_bytes) +
                                             " of memory by its estimate, more than this server's " +
                                             bytes_text(budget.max_run_memory_bytes) +
                                             " per run (--max-run-memory-mb)");
  if (std::optional<ConfigError> over =
          run_steps_over_budget(run, budget, "the campaign's costliest run", "shield.time.end_us", "shield_mesh_mm"))
    return over;
  if (cost.element_steps > budget.max_campaign_element_steps)
    return ConfigError("velocities_km_s", "the campaign's estimate, " + describe(cost) + ", exceeds this server's " +
                                              printf_string("%.3g", budget.max_campaign_element_steps) +
                                              " element-steps per campaign (--max-campaign-cost); fewer "
                                              "velocities or a coarser tolerance_mm make fewer runs");
  return std::nullopt;
}

std::optional<std::string> beyond_machine_memory(double bytes) {
  std::ifstream meminfo("/proc/meminfo");
  std::string key, unit;
  double kib = 0;
  while (meminfo >> key >> kib >> unit) {
    if (key != "MemTotal:") continue;
    if (bytes <= kib * 1024.0) return std::nullopt;
    return "needs about " + bytes_text(bytes) + " of memory, more than this machine's " + bytes_text(kib * 1024.0) +
           " (MemTotal)";
  }
  return std::nullopt;
}

std::string describe(const RunCost& c) {
  return printf_string(
             "%.3g elements (at most %.3g particles), %.3g steps of %.3g ns over %.4g us, %.3g element-steps "
             "(about %.2g h of one core), ",
             c.elements, c.particles_bound, c.steps, c.first_dt_s * 1e9, c.span_s * 1e6, c.element_steps,
             c.cpu_hours()) +
         bytes_text(c.memory_bytes) + " of memory";
}

std::string describe(const CampaignCost& c) {
  return printf_string("at most %.0f runs, %.3g element-steps (about %.2g h of one core); its costliest run ",
                       c.runs_bound, c.element_steps, c.element_steps * seconds_per_element_step / 3600.0) +
         describe(c.costliest_run) + "; its largest run needs " + bytes_text(c.run_memory_bytes);
}

json to_json(const RunCost& c) {
  return json{{"elements", c.elements},
              {"nodes", c.nodes},
              {"particles_bound", c.particles_bound},
              {"first_dt_ns", c.first_dt_s * 1e9},
              {"span_us", c.span_s * 1e6},
              {"steps", c.steps},
              {"element_steps", c.element_steps},
              {"cpu_hours", c.cpu_hours()},
              {"memory_mb", c.memory_bytes / 1e6}};
}

json to_json(const CampaignCost& c) {
  return json{{"runs_bound", c.runs_bound},
              {"element_steps", c.element_steps},
              {"costliest_run", to_json(c.costliest_run)},
              {"run_memory_mb", c.run_memory_bytes / 1e6}};
}

}  // namespace hvi
