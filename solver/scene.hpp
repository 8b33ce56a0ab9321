#pragma once
// A scene: what one run simulates (SPEC §3, §8). Built from JSON by load_scene (scene_io.hpp);
// the solver only ever sees this struct. Lengths in metres, velocities in m/s, times in seconds.
#include <algorithm>
#include <string>
#include <vector>

#include "material.hpp"

namespace hvi {

enum class EosKind { linear, mie_gruneisen };
enum class StrengthKind { mjc, elastic };
enum class Shape { sphere, plate, block };

// One solid part. Axisymmetric r–z description: r >= 0 is the radius, z the axis; impacts travel in -z.
struct PartSpec {
  std::string name;  // "projectile", "target", "bumper", "rear_wall", or a block's own name
  std::string material_name;  // file stem under configs/materials
  Material material;
  EosKind eos = EosKind::mie_gruneisen;
  StrengthKind strength = StrengthKind::mjc;
  Shape shape = Shape::block;

  // sphere: centre on the axis at z = center_z
  double diameter = 0;
  double center_z = 0;
  // plate: r in [0, radius], z in [front_z - thickness, front_z]
  double thickness = 0;
  double radius = 0;
  double front_z = 0;
  // block: r in [r_min, r_max], z in [z_min, z_max], cells_r x cells_z uniform quads
  double r_min = 0, r_max = 0, z_min = 0, z_max = 0;
  int cells_r = 0, cells_z = 0;

  double velocity_r = 0, velocity_z = 0;  // initial velocity
  // sphere, 3D formulation only (issue 15): the velocity's angle from the plate normal (rad), in
  // the x-z plane; the speed stays |velocity_z|
  double obliquity = 0;
  bool confine_radial = false;  // v_r = 0 on every node (laterally confined: 1D strain)
  bool fix_outer_edge = false;  // plate: nodes of the front-facing outer edge fixed in z (SPEC §1)
  // plate: its own fine-zone element edge (0: mesh.size). An experiment of issue 12: which plate's
  // mesh moves the Whipple verdict, the bumper's (the debris grain) or the rear wall's.
  double mesh_size = 0;
};

struct MeshSpec {
  double size = 0.25e-3;  // element edge length in the fine region (plates)
  // Element edge of the sphere (projectile); 0: `size`. Separate so that a campaign can refine a
  // small projectile while the shield keeps one mesh for every diameter (campaign/mesh_rule.hpp).
  double projectile_size = 0;
  double fine_radius = 0;  // plate: radius of the uniform fine zone (0: 1.5 x projectile diameter)
  double growth = 1.08;  // plate: ratio of successive radial element widths beyond the fine zone
  double max_size = 2e-3;  // plate: coarsest radial element width
};

// The mesh spec a plate is meshed with: `mesh`, with the plate's own size where it has one.
inline MeshSpec plate_mesh_spec(const MeshSpec& mesh, const PartSpec& plate) {
  MeshSpec spec = mesh;
  if (plate.mesh_size > 0) {
    spec.size = plate.mesh_size;
    spec.max_size = std::max(spec.max_size, spec.size);
  }
  return spec;
}

// What a converted element becomes (SPEC §1): a rigid discrete element that interacts only through
// contact (the published method), or an SPH particle that keeps the element's stress and material
// model and interacts with the other SPH particles as a continuum (issue 13; docs/solver.md).
enum class ParticleKind { des, sph };
// When an element that failed by temperature becomes particles (docs/solver.md "Molten elements
// convert once released"): at the criterion (SPEC §1 as written), or once its pressure has
// released (p <= 0), which a DES ring needs because it carries no pressure.
enum class MoltenConversion { released, at_criterion };

// How a particle's contact force on an element face is shared by the face's two nodes
// (docs/studies/axis_kink.md, an experiment of issue 12): by the linear shape functions at the contact
// point, or by shape function times nodal mass, so that the two nodes accelerate in proportion
// to their shape functions whatever their masses (a light axis node then is not driven ahead of
// its neighbour).
enum class FaceLoadSplit { shape, mass };

struct SolverSpec {
  double cfl_safety = 0.67;  // f in dt = f * min dt_e (SPEC §1, f <= 0.9)
  double bulk_viscosity_quadratic = 1.5;
  double bulk_viscosity_linear = 0.06;
  double hourglass_coefficient = 0.1;  // Flanagan–Belytschko viscous kappa
  double contact_penalty = 0.4;  // s in k = s m* / dt^2: the smallest that carries a 6.7 km/s shock (tests)
  double contact_damping = 0.0;  // solid contact dashpot, fraction of critical damping
  double contact_closing_fraction = 0.4;  // no node closes more than this fraction of an element per step
  // A solid contact node that slides onto a neighbouring face within this angle of its last keeps
  // its spring (degrees; 0 = off: every new face starts a new one). Axisymmetric path only.
  double contact_carry_angle_deg = 0.0;
  bool failure = true;  // Cockcroft–Latham and temperature failure, conversion to particles
  double friction = 0.01;  // Coulomb coefficient of particle contact (static = dynamic)
  // Particle contact dashpot, fraction of critical damping. Critical by default: a rigid particle
  // stands for a fragment that a km/s impact shocks, deforms and melts, so its normal impact is
  // inelastic (restitution ~0); undamped springs bounce it back elastically, which doubled the
  // impulse on a Whipple rear wall (docs/studies/debris_rebound.md).
  double particle_damping = 1.0;
  double particle_penalty = 0.4;  // s of the particle springs, k = s m* / dt_first^2
  int particles_per_element = 1;  // a converted element becomes n x n particles (1, 4 or 9; SPEC §1)
  ParticleKind particle_kind = ParticleKind::des;
  // Balsara's shear limiter of the SPH particles' viscosity (sph_axisymmetric.hpp
  // SphParams::shear_limiter); off only to measure what it does.
  bool sph_shear_limiter = true;
  // Read with the particle kind's default: released with DES rings, at the criterion with SPH
  // (its particles carry the pressure on; docs/solver.md "Molten elements convert once released").
  MoltenConversion molten_conversion = MoltenConversion::released;
  FaceLoadSplit face_load_split = FaceLoadSplit::shape;  // axisymmetric path only
  double energy_error_limit = 0.05;  // a run whose energy error exceeds this stops with status error
  double erosion_dt_ratio = 0.05;  // with failure on: an element whose step falls below this fraction of
      // the initial element step converts to a particle
  double dt_collapse_ratio = 1e-3;  // dt below this fraction of the first step: status error
  bool dormant_parts = true;  // leave parts at rest out of the loops until material nears them
  long max_steps = 50000000;
};

struct TimeSpec {
  bool relative_to_impact = true;  // times count from first projectile–target contact (SPEC §3 tau)
  double end = 20e-6;
  std::vector<double> snapshots;  // field output times, same reference as end
  double history_interval = 0.05e-6;
};

// Outcome classification of shield scenes (SPEC §5): the wall is the rear wall of a Whipple
// shield, or the target of a monolithic one.
struct ClassifySpec {
  bool enabled = false;
  std::string wall;  // part name of the wall that is judged
  bool stop_when_decided = true;  // stop once perforation is seen or the wall has settled
  double check_interval = 0.25e-6;
  double settled_fraction = 0.02;  // wall settled: its kinetic energy below this fraction of its peak
  // Physical thresholds of the verdict, the same on every mesh (SPEC §5; their reasons are in
  // docs/measurements.md, fixed before any score was looked at).
  double min_hole_diameter = 0.5e-3;  // m: a through-hole this wide (or wider) is a perforation
  // m: material of another part beyond the rear face is a perforation only through an opening this
  // wide (0: through any opening, radius > 0.1 mm). An experiment of issue 12: on meshes finer
  // than 0.25 mm the perforations near the limit come through a channel of one or two axis
  // columns (docs/studies/failure_transition.md "The fine meshes' perforations").
  double min_through_opening = 0;
  double min_spall_mass = 1.0e-6;  // kg (full ring): a detached piece this heavy (or heavier) is spall
  double spall_gap = 0.5e-3;  // m: a piece's centre must be farther than this beyond the rear face
  bool spall_needs_fracture = true;  // spall particles must come from fractured elements, not distortion
};

struct OutputSpec {
  bool hdf5 = true;
  bool pictures = true;  // SVG section views at each snapshot time
};

// The formulation a scene runs in (SPEC §1): the axisymmetric fast path, or 3D hexahedra for a
// scene that is not axisymmetric (issue 15; scene "formulation", "auto" picks 3D for an oblique
// projectile).
enum class Formulation { axisymmetric, three_d };

struct Scene {
  std::string name;
  Formulation formulation = Formulation::axisymmetric;
  std::string source_path;  // file it came from, for messages
  std::vector<PartSpec> parts;
  double projectile_gap = 0.05e-3;  // initial distance between projectile and target front face
  MeshSpec mesh;
  SolverSpec solver;
  TimeSpec time;
  ClassifySpec classify;
  OutputSpec output;
};

// The coarsest fine-zone element edge of the scene's plates: mesh.size, or a plate's own
// mesh_size where it is larger. The dormant parts' reach (solver/dormant_parts.hpp) covers two
// such elements, so a plate meshed coarser than the scene is not woken late.
inline double coarsest_plate_mesh_size(const Scene& scene) {
  double size = scene.mesh.size;
  for (const PartSpec& p : scene.parts) size = std::max(size, plate_mesh_spec(scene.mesh, p).size);
  return size;
}

}  // namespace hvi
