// Config input (SPEC §2, §3, §8): material and scene files load into SI structs, every class of bad
// input is refused with the field named, --set edits the raw JSON, and the CLI exits 2 on bad input
// without writing anything.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <numbers>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include "cli_support.hpp"
#include "config_error.hpp"
#include "material_io.hpp"
#include "run_result_json.hpp"
#include "scene_io.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string default_scene = std::string(HVI_SOURCE_DIR) + "/configs/scenes/sphere_on_plate.json";

using hvi::test::TempDir;

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Expects `action` to throw a ConfigError naming `field`, whose message contains `reason`.
void expect_refused(const std::function<void()>& action, const std::string& field, const std::string& reason) {
  try {
    action();
    ADD_FAILURE() << "accepted; expected refusal of " << field;
  } catch (const hvi::ConfigError& e) {
    EXPECT_EQ(e.field, field) << e.what();
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "message must be one line";
  }
}

// The default scene with one edit made to its raw JSON, then validated.
void expect_scene_refused(const std::function<void(json&)>& edit, const std::string& field, const std::string& reason) {
  json scene = hvi::load_json_file(default_scene);
  edit(scene);
  expect_refused([&] { hvi::scene_from_json(scene); }, field, reason);
}

json aa6061_inline() { return hvi::load_json_file(std::string(HVI_SOURCE_DIR) + "/configs/materials/aa6061-t6.json"); }

json block_scene() {
  return {{"name", "flyer_test"},
          {"blocks",
           {{{"name", "flyer"},
             {"material", "aa6061-t6"},
             {"eos", "linear"},
             {"strength", "elastic"},
             {"r_mm", {0, 1}},
             {"z_mm", {0, 10}},
             {"cells", {2, 40}},
             {"velocity_m_s", {0, -1000}},
             {"confine_radial", true}}}},
          {"time", {{"end_us", 1}}}};
}

}  // namespace

// ---- materials ----------------------------------------------------------------------------------

TEST(ConfigMaterial, FileHasSpecValuesInSI) {
  const hvi::Material m = hvi::load_material("aa6061-t6");
  EXPECT_EQ(m.name, "AA6061-T6");
  EXPECT_DOUBLE_EQ(m.density, 2700);
  EXPECT_DOUBLE_EQ(m.youngs_modulus, 70e9);
  EXPECT_DOUBLE_EQ(m.poisson_ratio, 0.33);
  EXPECT_DOUBLE_EQ(m.specific_heat, 910);
  EXPECT_DOUBLE_EQ(m.taylor_quinney, 0.9);
  EXPECT_DOUBLE_EQ(m.room_temperature, 293);
  EXPECT_DOUBLE_EQ(m.melting_temperature, 893);
  EXPECT_DOUBLE_EQ(m.critical_temperature, 804);
  EXPECT_DOUBLE_EQ(m.thermal_expansion, 2.34e-5);
  EXPECT_DOUBLE_EQ(m.cockcroft_latham_wc, 278e6);
  EXPECT_DOUBLE_EQ(m.strength.yield_pa, 292.6e6);
  EXPECT_DOUBLE_EQ(m.strength.q1_pa, 2.7e6);
  EXPECT_DOUBLE_EQ(m.strength.c1, 2160.7);
  EXPECT_DOUBLE_EQ(m.strength.q2_pa, 79.1e6);
  EXPECT_DOUBLE_EQ(m.strength.c2, 8.94);
  EXPECT_DOUBLE_EQ(m.strength.rate_sensitivity, 0.001);
  EXPECT_DOUBLE_EQ(m.strength.reference_strain_rate, 1.0);
  EXPECT_DOUBLE_EQ(m.strength.thermal_softening_m, 1.0);
  EXPECT_DOUBLE_EQ(m.mie_gruneisen.c0_m_s, 5240);
  EXPECT_DOUBLE_EQ(m.mie_gruneisen.s, 1.40);
  EXPECT_DOUBLE_EQ(m.mie_gruneisen.gamma0, 1.97);
  EXPECT_DOUBLE_EQ(m.mie_gruneisen.a, 0.48);
}

TEST(ConfigMaterial, ConfigDirComesFromEnvironment) {
  TempDir dir;
  json custom = aa6061_inline();
  custom["name"] = "Custom";
  custom["density_kg_m3"] = 1234;
  dir.write("materials/custom.json", custom.dump());
  ::setenv("HVI_CONFIG_DIR", dir.path.c_str(), 1);
  const hvi::Material m = hvi::load_material("custom");
  EXPECT_THROW(hvi::load_material("aa6061-t6"), hvi::ConfigError);  // not in the temp configs dir
  ::unsetenv("HVI_CONFIG_DIR");
  EXPECT_EQ(m.name, "Custom");
  EXPECT_DOUBLE_EQ(m.density, 1234);
  EXPECT_EQ(hvi::config_dir(), std::string(HVI_CONFIG_DIR));
}

TEST(ConfigMaterial, OutOfRangeAndInconsistentValuesRefused) {
  const auto refused = [](const std::function<void(json&)>& edit, const std::string& field, const std::string& reason) {
    json m = aa6061_inline();
    edit(m);
    expect_refused([&] { hvi::material_from_json(m, "projectile.material"); }, field, reason);
  };
  refused([](json& m) { m["poisson_ratio"] = 0.5; }, "projectile.material.poisson_ratio", "must be > 0 and < 0.5");
  refused([](json& m) { m["density_kg_m3"] = -1; }, "projectile.material.density_kg_m3", "(got -1)");
  refused([](json& m) { m["critical_temperature_k"] = 900; }, "projectile.material.critical_temperature_k",
          "<= melting_temperature_k (893)");
  refused([](json& m) { m["melting_temperature_k"] = 200; }, "projectile.material.melting_temperature_k",
          "> room_temperature_k (293)");
  refused([](json& m) { m["strength"]["yeld_mpa"] = 1; }, "projectile.material.strength.yeld_mpa", "unknown key");
  refused([](json& m) { m.erase("failure"); }, "projectile.material.failure", "is required");
  refused([](json& m) { m["mie_gruneisen"]["s"] = "1.4"; }, "projectile.material.mie_gruneisen.s", "must be a number");
}

TEST(ConfigMaterial, NameMustStayInsideConfigDir) {
  expect_refused([] { hvi::load_material("../scenes/sphere_on_plate"); }, "material", "file stem");
  expect_refused([] { hvi::load_material("no-such-alloy"); }, "material", "unknown material \"no-such-alloy\"");
}

TEST(ConfigMaterial, ErrorInFileNamesFieldAndFile) {
  TempDir dir;
  json broken = aa6061_inline();
  broken["taylor_quinney"] = 2;
  dir.write("materials/broken.json", broken.dump());
  ::setenv("HVI_CONFIG_DIR", dir.path.c_str(), 1);
  expect_refused([] { hvi::load_material("broken", "target.material"); }, "target.material.taylor_quinney",
                 "broken.json");
  dir.write("materials/garbled.json", "{\"density_kg_m3\": ");
  expect_refused([] { hvi::load_material("garbled", "target.material"); }, "target.material", "invalid JSON");
  ::unsetenv("HVI_CONFIG_DIR");
}

// ---- scenes -------------------------------------------------------------------------------------

TEST(ConfigScene, DefaultSceneLoadsInSI) {
  const hvi::Scene s = hvi::load_scene(default_scene);
  EXPECT_EQ(s.name, "sphere_on_plate");
  EXPECT_EQ(s.source_path, default_scene);
  ASSERT_EQ(s.parts.size(), 2u);

  const hvi::PartSpec& p = s.parts[0];
  EXPECT_EQ(p.name, "projectile");
  EXPECT_EQ(p.shape, hvi::Shape::sphere);
  EXPECT_EQ(p.material_name, "aa6061-t6");
  EXPECT_DOUBLE_EQ(p.material.density, 2700);
  EXPECT_EQ(p.eos, hvi::EosKind::mie_gruneisen);
  EXPECT_EQ(p.strength, hvi::StrengthKind::mjc);
  EXPECT_DOUBLE_EQ(p.diameter, 9.53e-3);
  EXPECT_DOUBLE_EQ(p.velocity_z, -300);
  EXPECT_DOUBLE_EQ(p.velocity_r, 0);
  EXPECT_DOUBLE_EQ(s.projectile_gap, 0.05e-3);
  EXPECT_DOUBLE_EQ(p.center_z, 0.05e-3 + 0.5 * 9.53e-3);

  const hvi::PartSpec& t = s.parts[1];
  EXPECT_EQ(t.name, "target");
  EXPECT_EQ(t.shape, hvi::Shape::plate);
  EXPECT_DOUBLE_EQ(t.thickness, 4e-3);
  EXPECT_DOUBLE_EQ(t.radius, 40e-3);
  EXPECT_DOUBLE_EQ(t.front_z, 0);
  EXPECT_TRUE(t.fix_outer_edge);

  EXPECT_DOUBLE_EQ(s.mesh.size, 0.25e-3);
  EXPECT_DOUBLE_EQ(s.mesh.max_size, 2e-3);
  EXPECT_DOUBLE_EQ(s.mesh.projectile_size, 0);  // the projectile at size_mm
  EXPECT_TRUE(s.time.relative_to_impact);
  EXPECT_DOUBLE_EQ(s.time.end, 5e-6);
  ASSERT_EQ(s.time.snapshots.size(), 3u);
  EXPECT_DOUBLE_EQ(s.time.snapshots[1], 2.5e-6);
  EXPECT_DOUBLE_EQ(s.time.history_interval, 0.05e-6);
  EXPECT_TRUE(s.output.hdf5);
  const hvi::SolverSpec defaults;  // no "solver" section: scene.hpp defaults
  EXPECT_EQ(s.solver.cfl_safety, defaults.cfl_safety);
  EXPECT_EQ(s.solver.max_steps, defaults.max_steps);
}

TEST(ConfigScene, BlockSceneWithInlineMaterial) {
  json j = block_scene();
  j["blocks"][0]["material"] = aa6061_inline();
  const hvi::Scene s = hvi::scene_from_json(j);
  ASSERT_EQ(s.parts.size(), 1u);
  const hvi::PartSpec& b = s.parts[0];
  EXPECT_EQ(b.name, "flyer");
  EXPECT_EQ(b.shape, hvi::Shape::block);
  EXPECT_EQ(b.material_name, "AA6061-T6");
  EXPECT_EQ(b.eos, hvi::EosKind::linear);
  EXPECT_EQ(b.strength, hvi::StrengthKind::elastic);
  EXPECT_DOUBLE_EQ(b.r_max, 1e-3);
  EXPECT_DOUBLE_EQ(b.z_max, 10e-3);
  EXPECT_EQ(b.cells_r, 2);
  EXPECT_EQ(b.cells_z, 40);
  EXPECT_DOUBLE_EQ(b.velocity_z, -1000);
  EXPECT_TRUE(b.confine_radial);
  EXPECT_FALSE(s.time.relative_to_impact);  // no impact to count from
}

TEST(ConfigScene, UnknownKeysRefused) {
  expect_scene_refused([](json& s) { s["colour"] = "red"; }, "colour", "unknown key");
  expect_scene_refused([](json& s) { s["projectile"]["diameter"] = 5; }, "projectile.diameter",
                       "did you mean \"diameter_mm\"");
  expect_scene_refused([](json& s) { s["solver"] = {{"cfl", 0.5}}; }, "solver.cfl", "unknown key");
}

TEST(ConfigScene, WrongTypesRefused) {
  expect_scene_refused([](json& s) { s["projectile"]["diameter_mm"] = "9.53"; }, "projectile.diameter_mm",
                       "must be a number");
  expect_scene_refused([](json& s) { s["target"]["fix_outer_edge"] = "yes"; }, "target.fix_outer_edge",
                       "must be true or false");
  expect_scene_refused([](json& s) { s["mesh"] = 0.25; }, "mesh", "must be an object");
  expect_scene_refused([](json& s) { s["projectile"]["material"] = 7; }, "projectile.material",
                       "material name or an inline material object");
  expect_scene_refused([](json& s) { s["time"]["snapshots_us"] = 7.3; }, "time.snapshots_us", "array of numbers");
  expect_refused(
      [] {
        json j = block_scene();
        j["blocks"][0]["cells"] = {2.5, 40};
        hvi::scene_from_json(j);
      },
      "blocks[0].cells[0]", "must be an integer");
}

TEST(ConfigScene, OutOfRangeRefused) {
  expect_scene_refused([](json& s) { s["projectile"]["diameter_mm"] = -1; }, "projectile.diameter_mm",
                       "must be > 0 and <= 100 (got -1)");
  expect_scene_refused([](json& s) { s["projectile"]["velocity_km_s"] = 31; }, "projectile.velocity_km_s", "<= 30");
  expect_scene_refused([](json& s) { s["solver"]["cfl_safety"] = 1.0; }, "solver.cfl_safety", "<= 0.9");
  expect_scene_refused([](json& s) { s["solver"]["particles_per_element"] = 2; }, "solver.particles_per_element",
                       "must be 1, 4 or 9");
  expect_scene_refused([](json& s) { s["solver"]["particle_kind"] = "fem"; }, "solver.particle_kind", "sph");
  expect_scene_refused([](json& s) { s["mesh"]["size_mm"] = 0; }, "mesh.size_mm", "> 0");
  expect_scene_refused([](json& s) { s["mesh"]["projectile_size_mm"] = -0.1; }, "mesh.projectile_size_mm", ">= 0");
  expect_scene_refused([](json& s) { s["mesh"]["projectile_size_mm"] = 51; }, "mesh.projectile_size_mm", "<= 50");
  expect_scene_refused([](json& s) { s["time"]["end_us"] = 0; }, "time.end_us", "> 0");
  expect_scene_refused([](json& s) { s["time"]["snapshots_us"] = {4, 3}; }, "time.snapshots_us[1]", "increase");
  expect_scene_refused([](json& s) { s["target"]["thickness_mm"] = 1e300; }, "target.thickness_mm", "<= 500");
  expect_refused(
      [] {
        json j = block_scene();
        j["blocks"][0]["r_mm"] = {1, 0.5};
        hvi::scene_from_json(j);
      },
      "blocks[0].r_mm", "r_min < r_max");
}

TEST(ConfigScene, NonFiniteNumbersRefused) {
  // JSON text cannot say NaN, but a scene built in code (campaign, HTTP) can.
  expect_scene_refused([](json& s) { s["projectile"]["diameter_mm"] = std::nan(""); }, "projectile.diameter_mm",
                       "finite");
  expect_scene_refused([](json& s) { s["mesh"]["growth"] = std::numeric_limits<double>::infinity(); }, "mesh.growth",
                       "finite");
}

// The verdict's thresholds are physical (SPEC §5): read in mm and mg, positive and finite; the
// element-counted ones they replaced are refused with their replacement named.
TEST(ConfigScene, ClassifyThresholdsArePhysical) {
  const hvi::Scene s = hvi::load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/monolithic.json",
                                       {"classify.min_hole_diameter_mm=0.75", "classify.spall_gap_mm=0.3"});
  EXPECT_DOUBLE_EQ(s.classify.min_hole_diameter, 0.75e-3);
  EXPECT_DOUBLE_EQ(s.classify.min_spall_mass, 1.0e-6);  // default: 1 mg
  EXPECT_DOUBLE_EQ(s.classify.spall_gap, 0.3e-3);
  const hvi::ClassifySpec defaults;
  EXPECT_DOUBLE_EQ(defaults.min_hole_diameter, 0.5e-3);
  EXPECT_DOUBLE_EQ(defaults.spall_gap, 0.5e-3);

  expect_scene_refused([](json& s) { s["classify"]["min_hole_diameter_mm"] = 0; }, "classify.min_hole_diameter_mm",
                       "> 0");
  expect_scene_refused([](json& s) { s["classify"]["min_spall_mass_mg"] = -1; }, "classify.min_spall_mass_mg", "> 0");
  expect_scene_refused([](json& s) { s["classify"]["spall_gap_mm"] = std::nan(""); }, "classify.spall_gap_mm",
                       "finite");
  expect_scene_refused([](json& s) { s["classify"]["min_hole_radius_elements"] = 4; },
                       "classify.min_hole_radius_elements", "replaced by classify.min_hole_diameter_mm");
  expect_scene_refused([](json& s) { s["classify"]["min_spall_mass_fraction"] = 0.01; },
                       "classify.min_spall_mass_fraction", "replaced by classify.min_spall_mass_mg");
  expect_scene_refused([](json& s) { s["classify"]["min_spall_pieces"] = 2; }, "classify.min_spall_pieces",
                       "replaced by classify.min_spall_mass_mg");
}

// SPEC §1: axisymmetric whenever the scene is, 3D otherwise: "auto" runs an oblique projectile in
// 3D, with its angle in radians.
TEST(ConfigScene, ObliqueProjectileRunsIn3D) {
  json j = json::parse(std::ifstream(default_scene));
  j["formulation"] = "auto";
  EXPECT_EQ(hvi::scene_from_json(j, "x").formulation, hvi::Formulation::axisymmetric);
  j["projectile"]["obliquity_deg"] = 45;
  const hvi::Scene s = hvi::scene_from_json(j, "x");
  EXPECT_EQ(s.formulation, hvi::Formulation::three_d);
  EXPECT_NEAR(s.parts.front().obliquity, std::numbers::pi / 4, 1e-15);
}

// The debris a scene gets when it names none (docs/results/default_particle_kind.md): SPH on the
// axisymmetric path, DES spheres in 3D (which has no SPH); either may be named on the first.
TEST(ConfigScene, DefaultDebrisIsSphOnTheAxisymmetricPathAndDesIn3D) {
  json j = json::parse(std::ifstream(default_scene));
  j["formulation"] = "auto";
  if (j.contains("solver")) j["solver"].erase("particle_kind");
  EXPECT_EQ(hvi::scene_from_json(j, "x").solver.particle_kind, hvi::ParticleKind::sph);
  j["solver"]["particle_kind"] = "des";
  EXPECT_EQ(hvi::scene_from_json(j, "x").solver.particle_kind, hvi::ParticleKind::des);
  j["solver"].erase("particle_kind");
  j["projectile"]["obliquity_deg"] = 45;
  EXPECT_EQ(hvi::scene_from_json(j, "x").solver.particle_kind, hvi::ParticleKind::des);
}

TEST(ConfigScene, StructuralRulesEnforced) {
  expect_scene_refused([](json& s) { s.erase("target"); }, "time.relative_to", "needs both a projectile and a target");
  expect_scene_refused(
      [](json& s) {
        s["formulation"] = "axisymmetric";
        s["projectile"]["obliquity_deg"] = 45;
      },
      "projectile.obliquity_deg", "not axisymmetric");
  expect_scene_refused([](json& s) { s["projectile"]["obliquity_deg"] = 85; }, "projectile.obliquity_deg", "");
  expect_scene_refused([](json& s) { s["formulation"] = "2d"; }, "formulation", "");
  // axisymmetric-only solver choices are refused in 3D, not ignored
  expect_scene_refused(
      [](json& s) {
        s["formulation"] = "3d";
        s["solver"]["particle_kind"] = "sph";
      },
      "solver.particle_kind", "axisymmetric only");
  expect_scene_refused(
      [](json& s) {
        s["formulation"] = "3d";
        s["solver"]["face_load_split"] = "mass";
      },
      "solver.face_load_split", "axisymmetric only");
  expect_scene_refused([](json& s) { s["solver"]["face_load_split"] = "area"; }, "solver.face_load_split", "");
  expect_scene_refused(
      [](json& s) {
        s["formulation"] = "3d";
        s["solver"]["contact_carry_angle_deg"] = 30;
      },
      "solver.contact_carry_angle_deg", "axisymmetric only");
  expect_scene_refused([](json& s) { s["solver"]["contact_carry_angle_deg"] = 75; }, "solver.contact_carry_angle_deg",
                       "");
  expect_scene_refused([](json& s) { s["target"].erase("thickness_mm"); }, "target.thickness_mm", "is required");
  expect_scene_refused(
      [](json& s) {
        s.erase("projectile");
        s.erase("target");
        s.erase("time");
      },
      "(top level)", "at least one part");
  expect_refused(
      [] {
        json j = block_scene();
        j["blocks"].push_back(j["blocks"][0]);
        hvi::scene_from_json(j);
      },
      "blocks[1].name", "used twice");
}

TEST(ConfigScene, MissingFileRefused) {
  expect_refused([] { hvi::load_scene("/nonexistent/scene.json"); }, "/nonexistent/scene.json", "cannot open");
}

TEST(ConfigScene, BadJsonRefusedNamingFile) {
  TempDir dir;
  const std::string bad = dir.write("bad.json", "{\"name\": \"x\",\n \"mesh\": }").string();
  expect_refused([&] { hvi::load_scene(bad); }, bad, "invalid JSON: parse error at line 2");
  // A literal too large for a double is a parse error, not an infinity.
  const std::string huge = dir.write("huge.json", "{\"mesh\": {\"size_mm\": 1e999}}").string();
  expect_refused([&] { hvi::load_scene(huge); }, huge, "invalid JSON");
}

// ---- --set overrides ----------------------------------------------------------------------------

TEST(ConfigOverride, NumbersStringsBooleansArrays) {
  const hvi::Scene s =
      hvi::load_scene(default_scene, {"target.thickness_mm=0.8", "mesh.size_mm=0.5", "projectile.eos=linear",
                                      "target.fix_outer_edge=false", "time.snapshots_us=[1,2,3,4]", "name=thin_plate"});
  EXPECT_DOUBLE_EQ(s.parts[1].thickness, 0.8e-3);
  EXPECT_DOUBLE_EQ(s.mesh.size, 0.5e-3);
  EXPECT_EQ(s.parts[0].eos, hvi::EosKind::linear);
  EXPECT_FALSE(s.parts[1].fix_outer_edge);
  ASSERT_EQ(s.time.snapshots.size(), 4u);
  EXPECT_DOUBLE_EQ(s.time.snapshots[3], 4e-6);
  EXPECT_EQ(s.name, "thin_plate");
}

TEST(ConfigOverride, ArrayElementsByBracketOrDot) {
  json j = block_scene();
  hvi::apply_override(j, "blocks[0].cells=[4,4]");
  hvi::apply_override(j, "blocks.0.r_mm[1]=2.5");
  hvi::apply_override(j, "blocks[0].material=aa6061-t6");
  const hvi::Scene s = hvi::scene_from_json(j);
  EXPECT_EQ(s.parts[0].cells_r, 4);
  EXPECT_EQ(s.parts[0].cells_z, 4);
  EXPECT_DOUBLE_EQ(s.parts[0].r_max, 2.5e-3);
}

TEST(ConfigOverride, CreatesMissingSection) {
  json j = hvi::load_json_file(default_scene);
  ASSERT_FALSE(j.contains("solver"));
  hvi::apply_override(j, "solver.cfl_safety=0.5");
  EXPECT_DOUBLE_EQ(hvi::scene_from_json(j).solver.cfl_safety, 0.5);
}

TEST(ConfigOverride, UnknownPathRefused) {
  json j = hvi::load_json_file(default_scene);
  hvi::apply_override(j, "target.thicknes_mm=0.8");
  expect_refused([&] { hvi::scene_from_json(j); }, "target.thicknes_mm", "unknown key");
  expect_refused([] { hvi::load_scene(default_scene, {"nosuch.section.key=1"}); }, "nosuch", "unknown key");
  expect_refused([] { hvi::load_scene(default_scene, {"blocks[0].cells=[4,4]"}); }, "blocks", "no such array");
  expect_refused([] { hvi::load_scene(default_scene, {"time.snapshots_us[3]=1"}); }, "time.snapshots_us[3]",
                 "out of range");
  expect_refused([] { hvi::load_scene(default_scene, {"projectile.material.density_kg_m3=-1"}); },
                 "projectile.material.density_kg_m3", "must be");
  expect_refused([] { hvi::load_scene(default_scene, {"projectile.material.failur.x=1"}); },
                 "projectile.material.failur", "unknown key");
  expect_refused(
      [] {
        hvi::load_scene(default_scene, {"projectile.material=nosuch", "projectile.material.x=1"});
      },
      "projectile.material", "unknown material");
  expect_refused([] { hvi::load_scene(default_scene, {"projectile.eos.x=1"}); }, "projectile.eos", "not an object");
}

// An override reaching into a material given by name edits an inline copy of its file, for that
// part only: sweeps over material data need no copied files.
TEST(ConfigOverride, MaterialFieldsOfANamedMaterial) {
  json j = hvi::load_json_file(default_scene);
  ASSERT_TRUE(j["projectile"]["material"].is_string());
  const hvi::Scene before = hvi::scene_from_json(j);
  hvi::apply_override(j, "projectile.material.failure.cockcroft_latham_wc_mpa=139");
  ASSERT_TRUE(j["projectile"]["material"].is_object());
  EXPECT_EQ(j["projectile"]["material"]["failure"]["cockcroft_latham_wc_mpa"], 139);
  const hvi::Scene after = hvi::scene_from_json(j);
  EXPECT_DOUBLE_EQ(after.parts[0].material.cockcroft_latham_wc, 139e6);
  EXPECT_DOUBLE_EQ(after.parts[0].material.density, before.parts[0].material.density);  // the rest copied
  EXPECT_EQ(after.parts[0].material_name, before.parts[0].material_name + " (edited)");
  EXPECT_DOUBLE_EQ(after.parts[1].material.cockcroft_latham_wc, before.parts[1].material.cockcroft_latham_wc);
}

TEST(ConfigOverride, MalformedAssignmentsRefused) {
  json j = hvi::load_json_file(default_scene);
  expect_refused([&] { hvi::apply_override(j, "mesh.size_mm"); }, "--set", "key.path=value");
  expect_refused([&] { hvi::apply_override(j, "mesh..size_mm=1"); }, "--set", "empty key");
  expect_refused([&] { hvi::apply_override(j, "time.snapshots_us[x]=1"); }, "--set", "array index");
  expect_refused([&] { hvi::apply_override(j, "mesh.size_mm=1e999"); }, "mesh.size_mm", "finite");
  expect_refused([&] { hvi::apply_override(j, "mesh.size_mm=nan"); }, "mesh.size_mm", "finite");
}

// ---- run result JSON ----------------------------------------------------------------------------

TEST(ConfigRunResult, KeysAndNonFiniteAsNull) {
  hvi::RunResult r;
  r.stop_reason = hvi::StopReason::end_time;
  r.steps = 12;
  r.final_dt = 2e-9;
  r.energy_error = std::nan("");
  r.measurements.residual_velocity_pct = 88.5;
  r.measurements.hole_diameter_mm = std::numeric_limits<double>::infinity();
  r.initial_energy.kinetic = 10;
  r.initial_energy.internal = 1;
  json j = hvi::to_json(r);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_FALSE(j.contains("error"));
  EXPECT_FALSE(j.contains("outcome"));
  EXPECT_TRUE(j["energy_error"].is_null());
  EXPECT_DOUBLE_EQ(j["measurements"]["residual_velocity_pct"].get<double>(), 88.5);
  EXPECT_TRUE(j["measurements"]["hole_diameter_mm"].is_null());
  EXPECT_TRUE(j["measurements"]["cloud_diameter_mm"].is_null());
  EXPECT_DOUBLE_EQ(j["final_dt_ns"].get<double>(), 2);
  EXPECT_DOUBLE_EQ(j["energy"]["initial"]["total_j"].get<double>(), 11);
  EXPECT_TRUE(j["hdf5"].is_null());
  EXPECT_TRUE(j["warnings"].is_array());
  for (const char* key : {"stop_reason", "steps", "elements", "particles", "wall_s", "nodes", "time_us", "min_dt_ns",
                          "momentum_error", "hourglass_fraction", "us_per_element_cycle"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.dump().find("NaN"), std::string::npos);

  r.status = hvi::RunStatus::error;
  r.error = "dt collapsed";
  r.hdf5_path = "out/x/run.h5";
  j = hvi::to_json(r);
  EXPECT_EQ(j["error"], "dt collapsed");
  EXPECT_EQ(j["hdf5"], "out/x/run.h5");
}

// ---- the command line ---------------------------------------------------------------------------

namespace {

struct Outcome {
  int exit_status;
  std::string stdout_text, stderr_text;
};

Outcome run_hvi(const std::string& args, const TempDir& dir) {
  const fs::path out = dir.path / "stdout.txt", err = dir.path / "stderr.txt";
  const std::string command = std::string(HVI_BINARY) + " " + args + " > " + out.string() + " 2> " + err.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

int count_lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

}  // namespace

TEST(ConfigCli, BadSetExitsTwoNamingFieldAndWritesNothing) {
  TempDir dir;
  const fs::path out = dir.path / "run_out";
  const Outcome o = run_hvi("run " + default_scene + " --set projectile.diameter_mm=-1 --out " + out.string(), dir);
  EXPECT_EQ(o.exit_status, 2);
  EXPECT_EQ(count_lines(o.stderr_text), 1) << o.stderr_text;
  EXPECT_NE(o.stderr_text.find("projectile.diameter_mm"), std::string::npos) << o.stderr_text;
  EXPECT_TRUE(o.stdout_text.empty());
  EXPECT_FALSE(fs::exists(out));
}

TEST(ConfigCli, UnknownSetPathExitsTwo) {
  TempDir dir;
  const fs::path out = dir.path / "run_out";
  const Outcome o = run_hvi("run " + default_scene + " --set mesh.sise_mm=0.5 --out " + out.string() + " --json", dir);
  EXPECT_EQ(o.exit_status, 2);
  EXPECT_EQ(count_lines(o.stderr_text), 1) << o.stderr_text;
  EXPECT_NE(o.stderr_text.find("mesh.sise_mm: unknown key"), std::string::npos) << o.stderr_text;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ConfigCli, BadArgumentsExitTwo) {
  TempDir dir;
  const fs::path out = dir.path / "run_out";
  Outcome o = run_hvi("run " + default_scene + " --frobnicate --out " + out.string(), dir);
  EXPECT_EQ(o.exit_status, 2);
  EXPECT_NE(o.stderr_text.find("--frobnicate"), std::string::npos) << o.stderr_text;
  o = run_hvi("run /nonexistent/scene.json --out " + out.string(), dir);
  EXPECT_EQ(o.exit_status, 2);
  EXPECT_NE(o.stderr_text.find("/nonexistent/scene.json"), std::string::npos) << o.stderr_text;
  EXPECT_FALSE(fs::exists(out));
  o = run_hvi("campaign x.json", dir);
  EXPECT_EQ(o.exit_status, 2);
  EXPECT_NE(o.stderr_text.find("x.json"), std::string::npos) << o.stderr_text;
  EXPECT_FALSE(fs::exists(dir.path / "hvi.db"));
}

TEST(ConfigCli, VersionAndHelp) {
  TempDir dir;
  Outcome o = run_hvi("--version", dir);
  EXPECT_EQ(o.exit_status, 0);
  EXPECT_EQ(o.stdout_text, std::string("hvi ") + HVI_VERSION + "\n");
  o = run_hvi("help", dir);
  EXPECT_EQ(o.exit_status, 0);
  EXPECT_NE(o.stdout_text.find("hvi run SCENE.json"), std::string::npos);
}

// Issue 14: `hvi run` crashed (SIGSEGV, exit 139) on 60,000 nested arrays, blocked forever on a
// FIFO and took the last of two equal keys. Each is now bad input: exit 2, one line, nothing written.
TEST(ConfigCli, DeepJsonDuplicateKeysAndFifoExitTwoWithoutACrashOrAHang) {
  TempDir dir;
  const fs::path out = dir.path / "run_out";
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string deep_file = dir.write("deep.json", deep).string();
  const auto refused = [&](const std::string& args, const std::string& reason) {
    const Outcome o = run_hvi(args + " --out " + out.string(), dir);
    EXPECT_EQ(o.exit_status, 2) << args;
    EXPECT_EQ(count_lines(o.stderr_text), 1) << o.stderr_text;
    EXPECT_NE(o.stderr_text.find(reason), std::string::npos) << o.stderr_text;
    EXPECT_FALSE(fs::exists(out));
  };
  refused("run " + deep_file, "nested deeper than 64 levels");
  refused("campaign " + deep_file + " --db " + (dir.path / "hvi.db").string(), "nested deeper than 64 levels");
  EXPECT_FALSE(fs::exists(dir.path / "hvi.db"));
  // --set values are read by the same reader (an argument holds at most 128 KiB: 60k levels).
  refused("run " + default_scene + " --set 'description=" + std::string(60000, '[') + std::string(60000, ']') + "'",
          "description: JSON nested deeper");
  refused("run " + dir.write("dup.json", R"({"mesh": {"size_mm": 0.5, "size_mm": 0.001}})").string(),
          "mesh.size_mm: key given twice");
  // A FIFO: refused at once (the timeout only guards the test: 124 would mean it blocked).
  const fs::path fifo = dir.path / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path err = dir.path / "fifo.err";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(("timeout 10 " + std::string(HVI_BINARY) + " run " + fifo.string() + " --out " +
                                  out.string() + " 2> " + err.string())
                                     .c_str());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(read_text(err).find("fifo.json: is not a regular file"), std::string::npos) << read_text(err);
  EXPECT_FALSE(fs::exists(out));
}

// Issue 14: a material file linked out of the configs folder (passwd.json -> /etc/passwd) was read,
// and the error showed its first bytes and the absolute configs path.
TEST(ConfigMaterial, LinkOutOfTheConfigsFolderIsRefusedWithoutItsBytesOrPaths) {
  TempDir dir;
  const fs::path configs = dir.path / "configs";
  fs::create_directories(configs / "materials");
  dir.write("outside/passwd", "root:x:0:0:SECRET-BYTES:/root:/bin/bash\n");
  fs::create_symlink(dir.path / "outside" / "passwd", configs / "materials" / "passwd.json");
  fs::copy_file(std::string(HVI_SOURCE_DIR) + "/configs/materials/aa6061-t6.json",
                configs / "materials" / "aa6061-t6.json");
  ::setenv("HVI_CONFIG_DIR", configs.c_str(), 1);
  const auto shows_nothing_it_should_not = [&](const std::string& message) {
    EXPECT_NE(message.find("leads outside the configs folder"), std::string::npos) << message;
    EXPECT_EQ(message.find("SECRET"), std::string::npos) << message;
    EXPECT_EQ(message.find("root:x"), std::string::npos) << message;
    EXPECT_EQ(message.find(dir.path.string()), std::string::npos) << message;
  };
  try {
    hvi::load_material("passwd", "target.material");
    ADD_FAILURE() << "accepted";
  } catch (const hvi::ConfigError& e) {
    EXPECT_EQ(e.field, "target.material");
    shows_nothing_it_should_not(e.what());
  }
  // Through the command line, by a scene naming it and by --set reaching into it.
  const Outcome named = run_hvi("run " + default_scene + " --set target.material=passwd", dir);
  EXPECT_EQ(named.exit_status, 2);
  shows_nothing_it_should_not(named.stderr_text);
  const Outcome edited =
      run_hvi("run " + default_scene + " --set target.material=passwd --set target.material.density_kg_m3=1", dir);
  EXPECT_EQ(edited.exit_status, 2);
  shows_nothing_it_should_not(edited.stderr_text);
  // A missing material names the file relative to the configs folder only.
  const Outcome missing = run_hvi("run " + default_scene + " --set target.material=nothing", dir);
  EXPECT_NE(missing.stderr_text.find("no file materials/nothing.json in the configs folder"), std::string::npos)
      << missing.stderr_text;
  EXPECT_EQ(missing.stderr_text.find(dir.path.string()), std::string::npos) << missing.stderr_text;
  ::unsetenv("HVI_CONFIG_DIR");
}

// Issue 14: a plate of radius 2000 mm at 0.001 mm grew past 4 GB before it was killed. Its memory
// estimate exceeds the machine's, so it is refused before anything is built or written.
TEST(ConfigCli, RunWhoseMemoryEstimateExceedsTheMachineIsRefusedWithTheEstimate) {
  TempDir dir;
  const fs::path out = dir.path / "run_out";
  const std::string huge = "run " + default_scene + " --set target.radius_mm=2000 --set mesh.size_mm=0.001";
  const auto start = std::chrono::steady_clock::now();
  const Outcome o = run_hvi(huge + " --out " + out.string(), dir);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(o.exit_status, 2);
  EXPECT_EQ(count_lines(o.stderr_text), 1) << o.stderr_text;
  for (const char* part : {"more than this machine's", "GB", "elements", "element-steps", "--force"})
    EXPECT_NE(o.stderr_text.find(part), std::string::npos) << part << ": " << o.stderr_text;
  EXPECT_FALSE(fs::exists(out));
  // --estimate says the same as JSON, and runs nothing.
  const Outcome estimate = run_hvi(huge + " --estimate --out " + out.string(), dir);
  EXPECT_EQ(estimate.exit_status, 0) << estimate.stderr_text;
  const json cost = json::parse(estimate.stdout_text);
  EXPECT_GT(cost["elements"].get<double>(), 1e7);
  EXPECT_GT(cost["memory_mb"].get<double>(), 1e6);
  EXPECT_FALSE(fs::exists(out));
}
