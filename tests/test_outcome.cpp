// Outcome classification (SPEC §5) on constructed states: a monolithic plate at rest, with its
// elements converted and its particles placed by hand, judged by the same OutcomeMonitor the runs
// use. Each case states the physical situation and the verdict SPEC §5 gives it; the first group
// builds the same physical state on the 0.5, 0.25 and 0.125 mm meshes and asks for the same
// verdict on each, since every threshold is physical (docs/measurements.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "scene_io.hpp"
#include "simulation.hpp"

using namespace hvi;

namespace {

constexpr double mm = 1e-3;
constexpr double kDensity = 2700;  // kg/m^3, AA6061-T6 (configs/materials/aa6061-t6.json)

// Full-ring mass in mg of a particle store's per-radian mass.
double ring_mg(double mass_per_radian) { return 2.0 * M_PI * mass_per_radian * 1e6; }

struct Centroid {
  double r, z;
};

struct Judged {
  Outcome outcome;
  std::optional<OutcomeEvidence> evidence;
};

// The project's monolithic shield (4.4 mm plate) at mesh size h, with a projectile too slow and too
// far away to matter: the state is what the test makes it.
class Plate {
 public:
  explicit Plate(double h_mm, const std::string& extra_set = "")
      : scene_(load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/monolithic.json", sets(h_mm, extra_set))),
        sim_(std::make_unique<Simulation>(scene_, RunOptions{})) {
    sim_->begin();
    target = part_of("target");
    projectile = part_of("projectile");
    front = scene_.parts[target].front_z;
    rear = front - scene_.parts[target].thickness;
    h = scene_.mesh.size;
  }

  State& state() { return sim_->state(); }
  double scene_thickness() const { return scene_.parts[target].thickness; }
  ParticleStore& particles() { return sim_->state().particles; }

  Centroid centroid(int e) const {
    Centroid c{0, 0};
    for (int n : sim_->state().elems.nodes[e]) {
      c.r += 0.25 * sim_->state().nodes.r[n];
      c.z += 0.25 * sim_->state().nodes.z[n];
    }
    return c;
  }

  // Live elements of `part` whose centroid satisfies `keep`.
  template <class Keep>
  std::vector<int> elements_where(int part, Keep keep) const {
    std::vector<int> out;
    const ElementStore& elems = sim_->state().elems;
    for (int e = 0; e < elems.size(); ++e)
      if (elems.part[e] == part && elems.alive[e] && keep(centroid(e))) out.push_back(e);
    return out;
  }
  template <class Keep>
  std::vector<int> wall_where(Keep keep) const {
    return elements_where(target, keep);
  }

  // Particles [first, end) made from the listed elements.
  struct Converted {
    int first, end;
  };
  Converted convert(const std::vector<int>& elements) {
    const int first = particles().size();
    convert_elements(state(), ConversionParams::from(scene_.solver), elements);
    return {first, particles().size()};
  }
  // Elements eroded away: converted, and their particles parked at rest well in front of the
  // plate, where they are neither behind the rear face nor near anything.
  void erode(const std::vector<int>& elements) {
    const Converted c = convert(elements);
    for (int i = c.first; i < c.end; ++i) {
      particles().z[i] = front + 20.0 * mm;
      particles().vz[i] = 0;
    }
  }
  // The particles as fractured by `mode`, moved rigidly by dz and given the axial velocity vz.
  void fly(const Converted& c, FailureMode mode, double dz, double vz) {
    for (int i = c.first; i < c.end; ++i) {
      particles().mode[i] = mode;
      particles().z[i] += dz;
      particles().vz[i] = vz;
    }
  }
  double mass_mg(const Converted& c) {
    double m = 0;
    for (int i = c.first; i < c.end; ++i) m += ring_mg(particles().mass[i]);
    return m;
  }

  Judged judge() const {
    OutcomeMonitor monitor(sim_->scene(), sim_->state());
    monitor.check(sim_->state());
    return {monitor.outcome(), monitor.evidence()};
  }

  int target = -1, projectile = -1;
  double front = 0, rear = 0, h = 0;

 private:
  int part_of(const std::string& name) const {
    for (std::size_t i = 0; i < scene_.parts.size(); ++i)
      if (scene_.parts[i].name == name) return static_cast<int>(i);
    ADD_FAILURE() << "no part " << name;
    return -1;
  }

  static std::vector<std::string> sets(double h_mm, const std::string& extra_set) {
    std::vector<std::string> v = {"mesh.size_mm=" + std::to_string(h_mm), "projectile.velocity_km_s=0.001",
                                  "projectile.gap_mm=5", "output.pictures=false", "output.hdf5=false"};
    if (!extra_set.empty()) v.push_back(extra_set);
    return v;
  }
  Scene scene_;
  std::unique_ptr<Simulation> sim_;
};

// ---- The same physical state on every mesh --------------------------------------------------

class SameVerdictOnEveryMesh : public ::testing::TestWithParam<double> {
 protected:
  Plate plate_{GetParam()};
};

INSTANTIATE_TEST_SUITE_P(MeshSizes, SameVerdictOnEveryMesh, ::testing::Values(0.5, 0.25, 0.125),
                         [](const ::testing::TestParamInfo<double>& info) {
                           std::string name = std::to_string(std::lround(info.param * 1000));
                           name.append("um");
                           return name.insert(0, 1, 'h');  // h500um, h250um, h125um
                         });

// The rear 0.5 mm of the plate (the mesh's rows nearest to it: 4.4 mm / lround(4.4 / h) thick, so
// 0.489 mm at h = 0.5 and 0.25, 0.503 mm at 0.125) within `radius` of the axis, converted to
// particles.
Plate::Converted convert_rear_disc(Plate& plate, double radius) {
  const std::vector<int> disc =
      plate.wall_where([&](Centroid c) { return c.r < radius && c.z < plate.rear + 0.5 * mm; });
  EXPECT_FALSE(disc.empty());
  return plate.convert(disc);
}

// A scab 1 mm clear of the wall: the disc shifted 1.5 mm down, its near face (0.49-0.50 mm above the
// rear face) now about 1 mm beyond it, its centre about 1.25 mm beyond.
constexpr double kScabShift = -1.5 * mm;

TEST_P(SameVerdictOnEveryMesh, UntouchedPlateHolds) {
  const Judged j = plate_.judge();
  EXPECT_EQ(j.outcome, Outcome::no_failure);
  EXPECT_FALSE(j.evidence.has_value());
}

// A 2 mm through-hole (every element with its centroid within 1 mm of the axis eroded) is
// perforation on every mesh, measured as 2 mm: the hole's edge is the node column at r = 1 mm,
// which every one of these meshes has.
TEST_P(SameVerdictOnEveryMesh, TwoMillimetreThroughHoleIsPerforation) {
  plate_.erode(plate_.wall_where([](Centroid c) { return c.r < 1.0 * mm; }));
  const Judged j = plate_.judge();
  EXPECT_EQ(j.outcome, Outcome::perforation);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_EQ(j.evidence->criterion, "hole through the wall's thickness");
  EXPECT_NEAR(j.evidence->hole_diameter_mm, 2.0, 1e-6);
  RecordProperty("hole_diameter_mm", std::to_string(j.evidence->hole_diameter_mm));
}

// A blind crater 3 mm wide through the front half of the plate: the rear half still closes it, so
// no perforation, on any mesh.
TEST_P(SameVerdictOnEveryMesh, BlindCraterIsNotPerforation) {
  const double mid = 0.5 * (plate_.front + plate_.rear);
  plate_.erode(plate_.wall_where([&](Centroid c) { return c.r < 1.5 * mm && c.z > mid; }));
  const Judged j = plate_.judge();
  EXPECT_EQ(j.outcome, Outcome::no_failure);
  EXPECT_FALSE(j.evidence.has_value());
}

// A 4 mm scab of the rear 0.5 mm, fractured, 1 mm clear of the face and flying off at 50 m/s: one
// piece of spall on every mesh, whose mass is the scab's: pi (2 mm)^2 x 0.5 mm x 2700 kg/m^3 =
// 16.96 mg, less or more the mesh's row thickness (0.489 or 0.503 mm, -2.2 % / +0.6 %), so within 3 %.
TEST_P(SameVerdictOnEveryMesh, DetachedRearScabIsSpall) {
  const Plate::Converted scab = convert_rear_disc(plate_, 2.0 * mm);
  plate_.fly(scab, FailureMode::cockcroft_latham, kScabShift, -50.0);
  const Judged j = plate_.judge();
  EXPECT_EQ(j.outcome, Outcome::spall);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_EQ(j.evidence->material, "target");
  EXPECT_EQ(j.evidence->count, scab.end - scab.first);  // one piece: the whole scab
  const double analytic_mg = M_PI * std::pow(2.0 * mm, 2) * 0.5 * mm * kDensity * 1e6;
  EXPECT_NEAR(j.evidence->mass_g * 1e3, analytic_mg, 0.03 * analytic_mg);
  EXPECT_NEAR(j.evidence->mass_g * 1e3, plate_.mass_mg(scab), 1e-9 * analytic_mg);
  EXPECT_EQ(j.evidence->hole_diameter_mm, 0.0);  // the plate still reaches the axis
  RecordProperty("spall_mass_mg", std::to_string(j.evidence->mass_g * 1e3));
}

// The same scab moving back toward the wall at 50 m/s is not leaving it: not spall.
TEST_P(SameVerdictOnEveryMesh, ScabMovingTowardTheWallIsNotSpall) {
  plate_.fly(convert_rear_disc(plate_, 2.0 * mm), FailureMode::cockcroft_latham, kScabShift, +50.0);
  EXPECT_EQ(plate_.judge().outcome, Outcome::no_failure);
}

// A 1 mm disc of the rear layer, 1.04 mg on the 0.5 and 0.25 mm meshes (0.489 mm thick) and 1.07 mg
// on the 0.125 mm one (0.503 mm): just over the 1 mg threshold on every mesh, so spall on every mesh.
TEST_P(SameVerdictOnEveryMesh, OneMilligramScabIsSpall) {
  const Plate::Converted scab = convert_rear_disc(plate_, 0.5 * mm);
  plate_.fly(scab, FailureMode::cockcroft_latham, kScabShift, -50.0);
  const Judged j = plate_.judge();
  EXPECT_EQ(j.outcome, Outcome::spall);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_GT(j.evidence->mass_g * 1e3, 1.03);
  EXPECT_LT(j.evidence->mass_g * 1e3, 1.08);
  RecordProperty("spall_mass_mg", std::to_string(j.evidence->mass_g * 1e3));
}

// ---- Perforation: openings and what passes them ---------------------------------------------

// A through-hole of one axis element column is 2 h wide: 0.5 mm at h = 0.25, the smallest opening
// the calibrated mesh resolves, and a perforation; at h = 0.125 it is 0.25 mm, below the threshold,
// until its second column erodes too.
TEST(Perforation, ThroughHoleFromHalfAMillimetre) {
  Plate calibrated(0.25);
  calibrated.erode(calibrated.wall_where([&](Centroid c) { return c.r < calibrated.h; }));
  const Judged j = calibrated.judge();
  EXPECT_EQ(j.outcome, Outcome::perforation);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_NEAR(j.evidence->hole_diameter_mm, 0.5, 1e-6);

  Plate fine(0.125);
  fine.erode(fine.wall_where([&](Centroid c) { return c.r < fine.h; }));
  EXPECT_EQ(fine.judge().outcome, Outcome::no_failure);
  fine.erode(fine.wall_where([&](Centroid c) { return c.r < 2.0 * fine.h; }));
  EXPECT_EQ(fine.judge().outcome, Outcome::perforation);
}

// Projectile material beyond the rear face inside an opening came through it: perforation however
// small the opening, here one 0.125 mm element column (0.25 mm, below the hole threshold).
TEST(Perforation, MaterialThroughANarrowChannel) {
  Plate plate(0.125);
  plate.erode(plate.wall_where([&](Centroid c) { return c.r < plate.h; }));
  ASSERT_EQ(plate.judge().outcome, Outcome::no_failure);  // the channel alone: too narrow
  const std::vector<int> piece = plate.elements_where(plate.projectile, [](Centroid) { return true; });
  ASSERT_FALSE(piece.empty());
  const Plate::Converted p = plate.convert({piece.front()});
  ASSERT_EQ(p.end, p.first + 1);
  plate.particles().r[p.first] = 0.05 * mm;
  plate.particles().z[p.first] = plate.rear - 0.5 * mm;
  plate.particles().vz[p.first] = -3000.0;
  const Judged j = plate.judge();
  EXPECT_EQ(j.outcome, Outcome::perforation);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_EQ(j.evidence->criterion, "material passed the wall's rear face through a hole");
  EXPECT_EQ(j.evidence->material, "projectile");
  EXPECT_NEAR(j.evidence->hole_diameter_mm, 0.25, 1e-6);
}

// With classify.min_through_opening_mm = 0.5 the same channel lets nothing count: material beyond
// the rear face is a perforation only through an opening as wide as a through-hole must be; behind
// a 0.5 mm opening (two 0.125 mm columns) it is one again.
TEST(Perforation, ThroughOpeningThresholdLeavesAChannelOut) {
  Plate plate(0.125, "classify.min_through_opening_mm=0.5");
  plate.erode(plate.wall_where([&](Centroid c) { return c.r < plate.h; }));
  const std::vector<int> piece = plate.elements_where(plate.projectile, [](Centroid) { return true; });
  const Plate::Converted p = plate.convert({piece.front()});
  plate.particles().r[p.first] = 0.05 * mm;
  plate.particles().z[p.first] = plate.rear - 0.5 * mm;
  plate.particles().vz[p.first] = -3000.0;
  EXPECT_EQ(plate.judge().outcome, Outcome::no_failure);
  plate.erode(plate.wall_where([&](Centroid c) { return c.r < 2.0 * plate.h; }));
  const Judged j = plate.judge();
  EXPECT_EQ(j.outcome, Outcome::perforation);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_EQ(j.evidence->criterion, "material passed the wall's rear face through a hole");
  EXPECT_NEAR(j.evidence->hole_diameter_mm, 0.5, 1e-6);
}

// Projectile material behind a 5 mm hole: perforation, with the material's mass and deepest point.
TEST(Perforation, MaterialBehindAHoleWithItsMass) {
  Plate plate(0.5);
  plate.erode(plate.wall_where([](Centroid c) { return c.r < 2.5 * mm; }));
  const std::vector<int> piece = plate.elements_where(plate.projectile, [](Centroid) { return true; });
  ASSERT_FALSE(piece.empty());
  const Plate::Converted p = plate.convert({piece.front()});
  ASSERT_EQ(p.end, p.first + 1);
  ParticleStore& particles = plate.particles();
  particles.r[p.first] = 0.2 * mm;
  particles.z[p.first] = plate.rear - 2.0 * mm;
  particles.vz[p.first] = -3000.0;
  const Judged j = plate.judge();
  EXPECT_EQ(j.outcome, Outcome::perforation);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_EQ(j.evidence->criterion, "material passed the wall's rear face through a hole");
  EXPECT_EQ(j.evidence->material, "projectile");
  EXPECT_EQ(j.evidence->count, 1);
  EXPECT_NEAR(j.evidence->mass_g, 2.0 * M_PI * particles.mass[p.first] * 1e3, 1e-12);
  EXPECT_NEAR(j.evidence->z_mm, (plate.rear - 2.0 * mm) / mm, 1e-9);
  EXPECT_NEAR(j.evidence->hole_diameter_mm, 5.0, 1e-6);
}

// Projectile material beyond the rear face without an opening cannot have come through: not a
// failure of the wall (and not spall: spall is the wall's own material).
TEST(Perforation, ForeignMaterialBehindAnIntactWallIsNotAFailure) {
  Plate plate(0.5);
  const std::vector<int> piece = plate.elements_where(plate.projectile, [](Centroid) { return true; });
  const Plate::Converted p = plate.convert({piece.front()});
  plate.particles().z[p.first] = plate.rear - 2.0 * mm;
  plate.particles().vz[p.first] = -1000.0;
  EXPECT_EQ(plate.judge().outcome, Outcome::no_failure);
}

// ---- Spall: what counts as a detached piece -------------------------------------------------

// Particles of elements removed because they folded, were crushed or stalled the step (mode none)
// are numerical removals, not spall; every fracture mode counts, including any added after this
// test was written (a FailureMode value it does not name).
TEST(Spall, OnlyFracturedMaterialCounts) {
  for (const FailureMode mode :
       {FailureMode::none, FailureMode::cockcroft_latham, FailureMode::temperature, static_cast<FailureMode>(200)}) {
    Plate plate(0.5);
    plate.fly(convert_rear_disc(plate, 2.0 * mm), mode, kScabShift, -50.0);
    EXPECT_EQ(plate.judge().outcome, mode == FailureMode::none ? Outcome::no_failure : Outcome::spall)
        << "mode " << static_cast<int>(mode);
  }
}

// Separate crumbs do not add up: the 1 mm disc of the 0.25 mm mesh (1.04 mg) split into its inner
// column (0.26 mg) and outer column (0.78 mg), 2.5 mm apart, is two pieces under 1 mg each, not
// spall; moved as one (its particles touching) it is one piece of 1.04 mg, spall.
TEST(Spall, PiecesAreJudgedOneByOne) {
  Plate plate(0.25);
  const Plate::Converted disc = convert_rear_disc(plate, 0.5 * mm);
  ASSERT_EQ(disc.end - disc.first, 4);
  plate.fly(disc, FailureMode::cockcroft_latham, kScabShift, -50.0);
  ParticleStore& p = plate.particles();
  for (int i = disc.first; i < disc.end; ++i)
    if (p.r[i] > 0.25 * mm) p.z[i] -= 2.5 * mm;
  EXPECT_EQ(plate.judge().outcome, Outcome::no_failure);
  for (int i = disc.first; i < disc.end; ++i)
    if (p.r[i] > 0.25 * mm) p.z[i] += 2.5 * mm;
  const Judged j = plate.judge();
  EXPECT_EQ(j.outcome, Outcome::spall);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_EQ(j.evidence->count, 4);
  EXPECT_NEAR(j.evidence->mass_g * 1e3, plate.mass_mg(disc), 1e-9);
}

// An element fragment that came loose whole (its neighbours eroded around it) is a piece too, and a
// fractured particle touching it belongs to it (within the particle's radius + the element's half
// size + 0.1 mm of its centroid); one farther away is a piece of its own.
TEST(Spall, LooseElementFragmentAndTheParticleTouchingIt) {
  Plate plate(0.5);
  const double row = plate.scene_thickness() / 9.0;  // 4.4 mm in lround(4.4 / 0.5) = 9 rows
  // The rear row within 2 mm of the axis, cut free: the row above it out to 2.5 mm eroded, and
  // the rear row's element beyond it (2 to 2.5 mm) converted, its particle kept.
  const std::vector<int> fragment =
      plate.wall_where([&](Centroid c) { return c.r < 2.0 * mm && c.z < plate.rear + row; });
  ASSERT_EQ(fragment.size(), 4u);
  plate.erode(plate.wall_where(
      [&](Centroid c) { return c.r < 2.5 * mm && c.z > plate.rear + row && c.z < plate.rear + 2.0 * row; }));
  const Plate::Converted neighbour = plate.convert(
      plate.wall_where([&](Centroid c) { return c.r > 2.0 * mm && c.r < 2.5 * mm && c.z < plate.rear + row; }));
  ASSERT_EQ(neighbour.end - neighbour.first, 1);
  // The fragment and the particle beside it, 1 mm clear of the face, leaving at 50 m/s.
  NodeStore& nodes = plate.state().nodes;
  std::vector<int> fragment_nodes;
  for (int e : fragment)
    for (int n : plate.state().elems.nodes[e]) fragment_nodes.push_back(n);
  std::sort(fragment_nodes.begin(), fragment_nodes.end());
  fragment_nodes.erase(std::unique(fragment_nodes.begin(), fragment_nodes.end()), fragment_nodes.end());
  for (int n : fragment_nodes) {
    nodes.z[n] += kScabShift;
    nodes.vz[n] = -50.0;
  }
  plate.fly(neighbour, FailureMode::cockcroft_latham, kScabShift, -50.0);

  double fragment_mg = 0;
  for (int e : fragment) fragment_mg += ring_mg(plate.state().elems.mass[e]);
  Judged j = plate.judge();
  EXPECT_EQ(j.outcome, Outcome::spall);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_EQ(j.evidence->count, 5);
  EXPECT_NEAR(j.evidence->mass_g * 1e3, fragment_mg + plate.mass_mg(neighbour), 1e-9);

  plate.particles().r[neighbour.first] += 1.0 * mm;  // 1.5 mm from the nearest centroid: apart
  j = plate.judge();
  EXPECT_EQ(j.outcome, Outcome::spall);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_EQ(j.evidence->count, 4);  // the heaviest piece: the fragment alone
  EXPECT_NEAR(j.evidence->mass_g * 1e3, fragment_mg, 1e-9);
}

// Spall beside an opening too narrow to be a perforation (one 0.125 mm column, 0.25 mm): the
// evidence measures the opening, so a reader can tell a wall that nearly perforated from a whole one.
TEST(Spall, EvidenceMeasuresAnOpeningBelowThePerforationThreshold) {
  Plate plate(0.125);
  plate.erode(plate.wall_where([&](Centroid c) { return c.r < plate.h; }));
  const Plate::Converted ring = plate.convert(
      plate.wall_where([&](Centroid c) { return c.r > 2.0 * mm && c.r < 3.0 * mm && c.z < plate.rear + plate.h; }));
  plate.fly(ring, FailureMode::cockcroft_latham, kScabShift, -50.0);
  const Judged j = plate.judge();
  EXPECT_EQ(j.outcome, Outcome::spall);
  ASSERT_TRUE(j.evidence.has_value());
  EXPECT_NEAR(j.evidence->hole_diameter_mm, 0.25, 1e-6);
}

// A 0.5 mm crumb of the rear 0.25 mm, 0.13 mg, flying off: far below 1 mg, not spall, on each mesh
// that can make it (the 0.5 mm one cannot: its lightest rear element, on the axis, is 1.04 mg).
TEST(Spall, CrumbWellUnderAMilligramIsNotSpall) {
  for (const double h : {0.25, 0.125}) {
    Plate plate(h);
    const std::vector<int> crumb =
        plate.wall_where([&](Centroid c) { return c.r < 0.25 * mm && c.z < plate.rear + 0.25 * mm; });
    ASSERT_FALSE(crumb.empty());
    const Plate::Converted c = plate.convert(crumb);
    EXPECT_NEAR(plate.mass_mg(c), 0.13, 0.01) << "h = " << h << " mm";
    plate.fly(c, FailureMode::cockcroft_latham, kScabShift, -50.0);
    EXPECT_EQ(plate.judge().outcome, Outcome::no_failure) << "h = " << h << " mm";
    RecordProperty(h > 0.2 ? "crumb_mass_mg_h250um" : "crumb_mass_mg_h125um", std::to_string(plate.mass_mg(c)));
  }
}

// Elements just converted (particles at their centroids, half an element from the face) have not
// detached, however they move; the spall gap is 0.5 mm, more than half of the coarsest element.
TEST(Spall, JustConvertedMaterialHasNotDetached) {
  for (const double h : {0.5, 0.25, 0.125}) {
    Plate plate(h);
    plate.fly(convert_rear_disc(plate, 2.0 * mm), FailureMode::temperature, 0.0, -200.0);
    EXPECT_EQ(plate.judge().outcome, Outcome::no_failure) << "h = " << h << " mm";
  }
}

}  // namespace
