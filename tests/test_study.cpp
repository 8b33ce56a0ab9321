// Studies (issue 6): the Richardson estimate on analytic sequences, the convergence study's CSV and
// JSON on known results, sweep and --param parsing, material overrides, the commands end to end on
// the cheapest meshes, and bad input (exit 2, one line naming the field, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "convergence.hpp"
#include "critical_diameter.hpp"
#include "failure_transition_study.hpp"
#include "json_reader.hpp"
#include "output_files.hpp"
#include "richardson.hpp"
#include "scene_variant.hpp"
#include "study_config.hpp"
#include "svg_plot.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hvi::study;

namespace {

const std::string piekutowski_1283 = std::string(HVI_SOURCE_DIR) + "/configs/scenes/piekutowski/4-1283.json";

using hvi::test::CommandResult;
using hvi::test::hvi_command;
using hvi::test::read_text;
using hvi::test::TempDir;

int count_lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace

// ---- Richardson ---------------------------------------------------------------------------------

// f(h) = f0 + C h^p exactly: the three-grid estimate recovers p and f0 to round-off (Celik et al.
// 2008, eqs. 3-4), for a constant refinement ratio ...
TEST(Richardson, RecoversOrderAndLimitOfAQuadraticSequence) {
  const auto f = [](double h) { return 3.0 + 2.0 * h * h; };
  const RichardsonEstimate r = richardson(0.5, f(0.5), 0.25, f(0.25), 0.125, f(0.125));
  ASSERT_EQ(r.kind, ConvergenceKind::monotone) << r.note;
  EXPECT_NEAR(*r.observed_order, 2.0, 1e-12);
  EXPECT_NEAR(*r.extrapolated, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.h_fine, 0.125);
  EXPECT_DOUBLE_EQ(r.ratio_fine, 2.0);
  // GCI_fine = 1.25 |(f1 - f2) / f1| / (r^p - 1) (Roache; Celik eq. 7).
  const double f1 = f(0.125), f2 = f(0.25);
  EXPECT_NEAR(*r.gci_fine_pct, 100.0 * 1.25 * std::abs((f1 - f2) / f1) / 3.0, 1e-10);
}

// ... and for unequal ratios (r21 = 1.5, r32 = 2), where p comes from the fixed-point iteration.
TEST(Richardson, RecoversFractionalOrderWithUnequalRatios) {
  const auto f = [](double h) { return 1.0 - 0.5 * std::pow(h, 1.5); };
  const RichardsonEstimate r = richardson(0.3, f(0.3), 0.1, f(0.1), 0.15, f(0.15));  // any order
  ASSERT_EQ(r.kind, ConvergenceKind::monotone) << r.note;
  EXPECT_NEAR(r.ratio_fine, 1.5, 1e-12);
  EXPECT_NEAR(r.ratio_coarse, 2.0, 1e-12);
  EXPECT_NEAR(*r.observed_order, 1.5, 1e-9);
  EXPECT_NEAR(*r.extrapolated, 1.0, 1e-9);
}

// Non-monotone and other sequences are named, never given an order they do not have.
TEST(Richardson, SaysSoWhenTheSequenceIsNotMonotoneOrNotConverging) {
  const RichardsonEstimate osc = richardson(1.0, 10.0, 0.5, 12.0, 0.25, 11.0);
  EXPECT_EQ(osc.kind, ConvergenceKind::oscillatory);
  EXPECT_FALSE(osc.observed_order);
  EXPECT_FALSE(osc.extrapolated);
  EXPECT_NE(osc.note.find("not monotone"), std::string::npos);

  // Changes 0.1 then 0.4 towards the fine end: p = ln(0.1/0.4)/ln 2 = -2.
  const RichardsonEstimate div = richardson(1.0, 10.0, 0.5, 10.1, 0.25, 10.5);
  EXPECT_EQ(div.kind, ConvergenceKind::diverging);
  ASSERT_TRUE(div.observed_order);
  EXPECT_NEAR(*div.observed_order, -2.0, 1e-12);
  EXPECT_FALSE(div.extrapolated);

  // Changes 1.0 then 0.9: p = ln(1/0.9)/ln 2 = 0.152, monotone but flagged.
  const RichardsonEstimate slow = richardson(1.0, 10.0, 0.5, 11.0, 0.25, 11.9);
  EXPECT_EQ(slow.kind, ConvergenceKind::monotone);
  EXPECT_NEAR(*slow.observed_order, std::log(1.0 / 0.9) / std::log(2.0), 1e-12);
  EXPECT_NE(slow.note.find("unreliable"), std::string::npos);

  const RichardsonEstimate same = richardson(1.0, 5.0, 0.5, 5.0, 0.25, 5.0);
  EXPECT_EQ(same.kind, ConvergenceKind::converged);
  EXPECT_DOUBLE_EQ(*same.extrapolated, 5.0);

  const RichardsonEstimate flat = richardson(1.0, 4.0, 0.5, 5.0, 0.25, 5.0);
  EXPECT_EQ(flat.kind, ConvergenceKind::flat_fine);
  EXPECT_FALSE(flat.observed_order);

  EXPECT_THROW(richardson(1.0, 1.0, 1.0, 2.0, 0.5, 3.0), std::invalid_argument);  // repeated size
  EXPECT_THROW(richardson(1.0, NAN, 0.5, 2.0, 0.25, 3.0), std::invalid_argument);  // not finite
}

// A series uses its three finest sizes that have a value (a run in error has none).
TEST(Richardson, SeriesUsesTheThreeFinestSizesWithValues) {
  const auto f = [](double h) { return 7.0 + h; };
  const std::vector<double> sizes = {1.0, 0.5, 0.25, 0.125, 0.0625};
  const std::vector<std::optional<double>> values = {f(1.0), f(0.5), f(0.25), std::nullopt, f(0.0625)};
  const RichardsonEstimate r = richardson_finest(sizes, values);
  ASSERT_EQ(r.kind, ConvergenceKind::monotone);
  EXPECT_DOUBLE_EQ(r.h_fine, 0.0625);
  EXPECT_DOUBLE_EQ(r.h_medium, 0.25);
  EXPECT_DOUBLE_EQ(r.h_coarse, 0.5);
  EXPECT_NEAR(*r.observed_order, 1.0, 1e-9);
  EXPECT_NEAR(*r.extrapolated, 7.0, 1e-9);
  EXPECT_EQ(richardson_finest({1.0, 0.5}, {1.0, 2.0}).kind, ConvergenceKind::insufficient);
}

// ---- convergence study: contents of the CSV and JSON ---------------------------------------------

// Results fed in by hand (no run): residual velocity 90 - 8 h^2 at 1, 0.5, 0.25, 0.125 mm; the
// 0.25 mm run in error. Checks what the files say against the closed form.
TEST(ConvergenceStudy, CsvAndJsonCarryErrorsAgainstExperimentFinestAndRichardson) {
  ConvergenceSpec spec;
  spec.name = "analytic";
  spec.scene_path = piekutowski_1283;
  ConvergenceStudy study = prepare_convergence(spec, "");
  ASSERT_EQ(study.sizes_mm, (std::vector<double>{1.0, 0.5, 0.25, 0.125}));
  ASSERT_TRUE(study.reference) << "reference/piekutowski.json has shot 4-1283";
  EXPECT_DOUBLE_EQ(study.reference->residual_pct.exp.value(), 95.2);
  for (std::size_t i = 0; i < study.runs.size(); ++i) {
    const double h = study.sizes_mm[i];
    EXPECT_DOUBLE_EQ(study.runs[i].scene.mesh.size, h * 1e-3);  // the size override reached the scene
    hvi::RunResult& r = study.runs[i].result;
    r.status = hvi::RunStatus::ok;
    r.measurements.residual_velocity_pct = 90.0 - 8.0 * h * h;
    r.measurements.converted_pct = 100.0;
    study.runs[i].wall_s = 1.0 / h;
  }
  // One run in error: no measurements, and not in the Richardson triple.
  study.runs[2].result.status = hvi::RunStatus::error;
  study.runs[2].result.error = "time step collapsed";
  analyse_convergence(study);

  const json doc = convergence_json(study);
  EXPECT_TRUE(all_numbers_finite(doc));
  const json& resid = doc["metrics"]["residual_velocity_pct"];
  EXPECT_DOUBLE_EQ(resid["experiment"].get<double>(), 95.2);
  // Finest = 0.125 mm: 89.875. Against experiment: value - 95.2; against the finest: value - 89.875.
  EXPECT_NEAR(resid["error_vs_experiment"][0].get<double>(), 82.0 - 95.2, 1e-12);
  EXPECT_NEAR(resid["error_vs_finest"][1].get<double>(), 88.0 - 89.875, 1e-12);
  EXPECT_TRUE(resid["values"][2].is_null());
  EXPECT_DOUBLE_EQ(resid["error_vs_finest"][3].get<double>(), 0.0);
  // Richardson on 1, 0.5, 0.125 (the 0.25 run has no value): unequal ratios, exact p = 2, limit 90.
  EXPECT_EQ(resid["richardson"]["kind"], "monotone");
  EXPECT_NEAR(resid["richardson"]["observed_order"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(resid["richardson"]["extrapolated"].get<double>(), 90.0, 1e-9);
  EXPECT_NEAR(resid["error_vs_extrapolated"][0].get<double>(), -8.0, 1e-9);
  // A constant is mesh-independent.
  EXPECT_EQ(doc["metrics"]["converted_pct"]["richardson"]["kind"], "converged");
  ASSERT_EQ(doc["notes"].size(), 1u);
  EXPECT_NE(doc["notes"][0].get<std::string>().find("time step collapsed"), std::string::npos);

  const std::string csv = convergence_csv(study);
  std::istringstream lines(csv);
  std::string header, row1;
  std::getline(lines, header);
  std::getline(lines, row1);
  EXPECT_EQ(count_lines(csv), 5);  // header + one row per size
  EXPECT_EQ(header.rfind("size_mm,status,outcome,elements,particles,steps,wall_s,us_per_element_cycle", 0), 0u);
  EXPECT_NE(header.find("residual_velocity_pct_err_exp"), std::string::npos);
  EXPECT_NE(header.find("residual_velocity_pct_err_richardson"), std::string::npos);
  EXPECT_EQ(row1.rfind("1,ok,,", 0), 0u) << row1;
  EXPECT_NE(row1.find(",82,-13.2,"), std::string::npos) << row1;  // value, value - exp
  EXPECT_NE(csv.find("\n0.25,error,"), std::string::npos);

  const std::string svg = convergence_svg(study);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
}

// ---- variants, --param, sweep documents ---------------------------------------------------------

TEST(StudyVariants, MaterialFieldOverrideInlinesTheNamedMaterial) {
  const json resolved = variant_json(piekutowski_1283, {"projectile.material.density_kg_m3=7800"});
  ASSERT_TRUE(resolved["projectile"]["material"].is_object());
  EXPECT_EQ(resolved["projectile"]["material"]["name"], "aa6061-t6 (edited)");
  EXPECT_EQ(resolved["target"]["material"], "aa6061-t6");  // untouched
  const hvi::Scene scene = variant_scene(resolved, piekutowski_1283);
  EXPECT_DOUBLE_EQ(scene.parts[0].material.density, 7800.0);
  EXPECT_DOUBLE_EQ(scene.parts[0].material.youngs_modulus, 70e9);  // the rest from the file
  EXPECT_DOUBLE_EQ(scene.parts[1].material.density, 2700.0);
  // A misspelt material field is still refused by the scene's own validation, naming it.
  try {
    variant_scene(variant_json(piekutowski_1283, {"projectile.material.densty_kg_m3=1"}), piekutowski_1283);
    ADD_FAILURE() << "accepted a misspelt material field";
  } catch (const hvi::ConfigError& e) {
    EXPECT_EQ(e.field, "projectile.material.densty_kg_m3");
  }
}

TEST(StudyVariants, ParamSplitsValuesOutsideBracketsAndRefusesBadInput) {
  const ParamValues p = parse_param("solver.friction=0,0.01,0.05");
  EXPECT_EQ(p.path, "solver.friction");
  EXPECT_EQ(p.values, (std::vector<std::string>{"0", "0.01", "0.05"}));
  EXPECT_EQ(parse_param("time.snapshots_us=[0,5],[0,7]").values, (std::vector<std::string>{"[0,5]", "[0,7]"}));
  EXPECT_EQ(parse_param("projectile.eos=linear,mie_gruneisen").values.size(), 2u);
  const auto field_of = [](const std::string& text) {
    try {
      parse_param(text);
    } catch (const hvi::ConfigError& e) {
      return e.field;
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field_of("solver.friction"), "--param");  // no '='
  EXPECT_EQ(field_of("=1,2"), "--param");  // no path
  EXPECT_EQ(field_of("solver.friction="), "solver.friction");
  EXPECT_EQ(field_of("solver.friction=0,,1"), "solver.friction");
  EXPECT_EQ(parse_sizes("1,0.5,0.25,0.125", "--sizes", 4), (std::vector<double>{1, 0.5, 0.25, 0.125}));
  EXPECT_THROW(parse_sizes("1,0.5,0.25", "--sizes", 4), hvi::ConfigError);
  EXPECT_THROW(parse_sizes("1,x,0.25,0.1", "--sizes", 4), hvi::ConfigError);
  EXPECT_THROW(parse_sizes("1,1,0.25,0.1", "--sizes", 4), hvi::ConfigError);
}

// The committed sensitivity study reads, and every one of its variants is a valid scene that
// differs from the baseline where it says.
TEST(StudyVariants, SensitivityConfigOf4_1360Validates) {
  const std::string path = std::string(HVI_SOURCE_DIR) + "/configs/studies/sensitivity_4-1360.json";
  const SweepSpec spec = sweep_from_json(hvi::load_json_file(path), path);
  EXPECT_EQ(spec.parameters.size(), 6u);  // element count, EOS, density, friction, Wc, damping
  const SweepStudy study = prepare_sweep(spec, "");
  EXPECT_EQ(study.baseline.scene.name, "4-1360");
  for (const SweepPoint& p : study.points) {
    SCOPED_TRACE(p.run.id);
    const hvi::Scene& s = p.run.scene;
    const std::string& name = spec.parameters[p.parameter].name;
    if (name == "friction") {
      EXPECT_DOUBLE_EQ(s.solver.friction, std::stod(p.label));
    } else if (name == "damping") {
      EXPECT_DOUBLE_EQ(s.solver.particle_damping, std::stod(p.label));
    } else if (name == "density") {
      EXPECT_DOUBLE_EQ(s.parts[0].material.density, std::stod(p.label.substr(0, 4)));
    } else if (name == "Wc") {
      EXPECT_DOUBLE_EQ(s.parts[0].material.cockcroft_latham_wc, 1e6 * std::stod(p.label.substr(0, 3)));
      EXPECT_DOUBLE_EQ(s.parts[1].material.cockcroft_latham_wc, 1e6 * std::stod(p.label.substr(0, 3)));
    }
  }
}

// ---- the commands, end to end ---------------------------------------------------------------------

// Bad input exits 2 with one line on stderr naming the field, and writes nothing.
TEST(StudyCommand, BadParamExitsTwoNamingTheFieldAndWritesNothing) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  const std::string base = "study sweep '" + piekutowski_1283 + "' --out '" + out.string() + "' ";
  const struct {
    const char* args;
    const char* field;
  } cases[] = {
      {"--param solver.friction=0,2", "solver.friction: must be >= 0 and <= 1 (got 2)"},
      {"--param solver.frction=0,1", "solver.frction"},
      {"--param solver.friction=0,abc", "solver.friction"},
      {"--param solver.friction", "--param"},
      {"--param =1,2", "--param"},
      {"--param projectile.material.density_kg_m3=7800,-1", "projectile.material.density_kg_m3"},
      {"", "--param"},  // a scene sweep needs a parameter
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const CommandResult r = hvi_command(base + c.args, dir.path);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.field), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(fs::exists(out));
  }
  const CommandResult sizes =
      hvi_command("study convergence '" + piekutowski_1283 + "' --sizes 1,0.5 --out '" + out.string() + "'", dir.path);
  EXPECT_EQ(sizes.status, 2);
  EXPECT_NE(sizes.err.find("--sizes: needs at least 4 sizes"), std::string::npos) << sizes.err;
  EXPECT_FALSE(fs::exists(out));
}

// A sweep and a convergence series on the coarsest meshes (milliseconds per run), then the report
// that collects them: the files exist and say what the runs said.
TEST(StudyCommand, SweepConvergenceAndReportWriteTheirFiles) {
  TempDir dir;
  const fs::path studies = dir.path / "studies";
  const CommandResult sweep =
      hvi_command("study sweep '" + piekutowski_1283 + "' --set mesh.size_mm=2 --param solver.friction=0,0.05 --out '" +
                      (studies / "sweep").string() + "'",
                  dir.path);
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  const json s = hvi::load_json_file((studies / "sweep" / "sweep.json").string());
  ASSERT_EQ(s["parameters"].size(), 1u);
  ASSERT_EQ(s["parameters"][0]["values"].size(), 2u);
  for (const json& v : s["parameters"][0]["values"]) {
    // change = value - baseline, exactly as the two stored values say.
    const double value = v["measurements"]["converted_pct"].get<double>();
    const double base = s["baseline"]["measurements"]["converted_pct"].get<double>();
    EXPECT_NEAR(v["change_vs_baseline"]["converted_pct"].get<double>(), value - base, 1e-12);
  }
  EXPECT_EQ(count_lines(read_text(studies / "sweep" / "sweep.csv")), 4);  // header, baseline, 2 values
  EXPECT_TRUE(fs::exists(studies / "sweep" / "runs" / "baseline" / "summary.json"));
  EXPECT_EQ(read_text(studies / "sweep" / "sweep.svg").rfind("<svg", 0), 0u);

  const CommandResult conv = hvi_command("study convergence '" + piekutowski_1283 + "' --sizes 2,1.5,1,0.75 --out '" +
                                             (studies / "conv").string() + "' --json",
                                         dir.path);
  ASSERT_EQ(conv.status, 0) << conv.err;
  const json c = json::parse(conv.out);
  ASSERT_EQ(c["runs"].size(), 4u);
  EXPECT_DOUBLE_EQ(c["runs"][0]["size_mm"].get<double>(), 2.0);
  EXPECT_GT(c["runs"][3]["elements"].get<int>(), c["runs"][0]["elements"].get<int>());
  for (const json& run : c["runs"]) EXPECT_GT(run["wall_s"].get<double>(), 0.0);
  EXPECT_EQ(count_lines(read_text(studies / "conv" / "convergence.csv")), 5);
  EXPECT_NE(read_text(studies / "conv" / "convergence.md").find("Richardson"), std::string::npos);

  const CommandResult rep = hvi_command("study report --dir '" + studies.string() + "'", dir.path);
  ASSERT_EQ(rep.status, 0) << rep.err;
  const std::string md = read_text(studies / "report.md"), html = read_text(studies / "report.html");
  EXPECT_NE(md.find("## Convergence: 4-1283-convergence"), std::string::npos);
  EXPECT_NE(md.find("## Sweep: 4-1283-sweep"), std::string::npos);
  EXPECT_NE(md.find("](conv/convergence.svg)"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);  // plots inlined
  EXPECT_NE(html.find("<table>"), std::string::npos);
}

// The critical-diameter study runs the campaign once per size h with the whole mesh at h: the
// campaign's shield_mesh_mm = h and the projectile at the shield's size (its rule off), which the
// study's document says.
TEST(CriticalDiameterStudy, EachCampaignRunsShieldAndProjectileAtItsSize) {
  const std::string path = std::string(HVI_SOURCE_DIR) + "/configs/studies/critical_diameter_whipple_7kms.json";
  const hvi::study::CriticalDiameterStudy study =
      hvi::study::prepare_critical_diameter(hvi::study::critical_diameter_from_json(hvi::load_json_file(path), path));
  ASSERT_EQ(study.campaigns.size(), study.sizes_mm.size());
  for (std::size_t i = 0; i < study.campaigns.size(); ++i) {
    const hvi::CampaignSpec& c = study.campaigns[i];
    EXPECT_EQ(c.mesh_rule.shield_mesh_mm, study.sizes_mm[i]);
    EXPECT_EQ(c.mesh_rule.projectile_elements_per_diameter, 0.0);
    const nlohmann::json scene = hvi::campaign_run_scene(c, 7, 1.0);
    EXPECT_DOUBLE_EQ(scene["mesh"]["size_mm"].get<double>(), study.sizes_mm[i]);
    EXPECT_DOUBLE_EQ(scene["mesh"]["projectile_size_mm"].get<double>(), study.sizes_mm[i]);
  }
  EXPECT_NE(hvi::study::critical_diameter_json(study).value("projectile_mesh", "").find("shield mesh"),
            std::string::npos);
}

// The failure-transition study reads its grid on the campaign's 1e-4 mm grid and runs each size's
// campaign at that size, projectile included, at the one velocity.
TEST(FailureTransitionStudy, ReadsItsGridAndRunsEachSizeAtItsMesh) {
  const std::string path = std::string(HVI_SOURCE_DIR) + "/configs/studies/failure_transition_whipple_7kms.json";
  const FailureTransitionStudy study =
      prepare_failure_transition(failure_transition_from_json(hvi::load_json_file(path), path));
  ASSERT_EQ(study.spec.diameters_mm.size(), 23u);  // 3.5 to 9 mm by 0.25
  EXPECT_DOUBLE_EQ(study.spec.diameters_mm.front(), 3.5);
  EXPECT_DOUBLE_EQ(study.spec.diameters_mm.back(), 9.0);
  EXPECT_DOUBLE_EQ(study.spec.diameters_mm[5], 4.75);
  ASSERT_EQ(study.campaigns.size(), 3u);
  for (std::size_t i = 0; i < study.campaigns.size(); ++i) {
    const hvi::CampaignSpec& c = study.campaigns[i];
    EXPECT_EQ(c.velocities_km_s, std::vector<double>{7.0});
    const json scene = failure_transition_run_scene(study, i, 4.75);
    EXPECT_DOUBLE_EQ(scene["mesh"]["size_mm"].get<double>(), study.sizes_mm[i]);
    EXPECT_DOUBLE_EQ(scene["mesh"]["projectile_size_mm"].get<double>(), study.sizes_mm[i]);
    EXPECT_EQ(scene, hvi::campaign_run_scene(c, 7, 4.75));
  }
  // With a fixed projectile mesh only the shield is refined.
  json doc = hvi::load_json_file(path);
  doc["projectile_size_mm"] = 0.25;
  const FailureTransitionStudy fixed = prepare_failure_transition(failure_transition_from_json(doc, path));
  for (std::size_t i = 0; i < fixed.campaigns.size(); ++i) {
    const json scene = failure_transition_run_scene(fixed, i, 4.75);
    EXPECT_DOUBLE_EQ(scene["mesh"]["size_mm"].get<double>(), fixed.sizes_mm[i]);
    EXPECT_DOUBLE_EQ(scene["mesh"]["projectile_size_mm"].get<double>(), 0.25);
  }
  EXPECT_NE(failure_transition_json(fixed).value("projectile_mesh", "").find("only the shield"), std::string::npos);
}

TEST(FailureTransitionStudy, RefusesAGridThatIsNotOne) {
  const std::string campaign = std::string(HVI_SOURCE_DIR) + "/configs/campaigns/whipple.json";
  const auto read = [&](const json& grid) {
    const json doc = {
        {"study", "failure_transition"}, {"campaign", campaign}, {"velocity_km_s", 7}, {"diameter_grid_mm", grid}};
    return failure_transition_from_json(doc, "study.json");
  };
  for (const json& grid : {json::array({5, 4, 0.5}), json::array({4, 5, 0.5}), json::array({4, 5}),
                           json::array({4, 5, 0}), json::array({1, 90, 0.1})}) {
    SCOPED_TRACE(grid.dump());
    try {
      read(grid);
      ADD_FAILURE() << "accepted";
    } catch (const hvi::ConfigError& e) {
      EXPECT_EQ(e.field.rfind("diameter_grid_mm", 0), 0u) << e.field;  // the array or its element
    }
  }
  EXPECT_EQ(read(json::array({4, 6, 0.5})).diameters_mm.size(), 5u);
}

// End to end on the coarsest mesh (a fraction of a second per run): the files, one verdict per
// diameter, a d50 inside the scanned range and consistent with the verdicts, and a second
// invocation that finds every run in the store.
TEST(StudyCommand, FailureTransitionWritesItsFilesAndReusesStoredRuns) {
  TempDir dir;
  const fs::path study =
      dir.write("t.json", json{{"study", "failure_transition"},
                               {"name", "t"},
                               {"campaign", std::string(HVI_SOURCE_DIR) + "/configs/campaigns/whipple.json"},
                               // DES rings: the grid brackets their step on this mesh (SPH
                               // debris, the default, fails at every diameter of it).
                               {"set", {"shield.solver.particle_kind=des"}},
                               {"velocity_km_s", 7},
                               {"diameter_grid_mm", {5.5, 8.5, 0.5}},
                               {"sizes_mm", {1}}}
                              .dump());
  const fs::path out = dir.path / "out";
  const std::string args = "study transition '" + study.string() + "' --out '" + out.string() + "'";
  const CommandResult first = hvi_command(args, dir.path);
  ASSERT_EQ(first.status, 0) << first.err;
  for (const char* f : {"failure_transition.json", "failure_transition.svg", "failure_transition.md"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const json doc = hvi::load_json_file((out / "failure_transition.json").string());
  ASSERT_EQ(doc["series"].size(), 1u);
  const json& runs = doc["series"][0]["runs"];
  ASSERT_EQ(runs.size(), 7u);
  double max_hold = 0, min_fail = 1e9;
  for (const json& r : runs) {
    ASSERT_TRUE(r["verdict"] == "fails" || r["verdict"] == "holds") << r.dump();
    if (r["verdict"] == "fails") min_fail = std::min(min_fail, r["diameter_mm"].get<double>());
    else max_hold = std::max(max_hold, r["diameter_mm"].get<double>());
  }
  const json& fit = doc["series"][0]["fit"];
  ASSERT_TRUE(fit["d50_mm"].is_number()) << fit.dump();
  const double d50 = fit["d50_mm"].get<double>();
  // Between the verdicts' overlap ends (or on the edge of a step).
  EXPECT_GE(d50, std::min(max_hold, min_fail) - 1e-9);
  EXPECT_LE(d50, std::max(max_hold, min_fail) + 1e-9);
  EXPECT_NE(first.out.find("| h mm | runs | fail | d50 mm"), std::string::npos);
  const CommandResult second = hvi_command(args, dir.path);
  ASSERT_EQ(second.status, 0) << second.err;
  int stored = 0;
  for (std::size_t at = second.err.find(", stored)"); at != std::string::npos;
       at = second.err.find(", stored)", at + 1))
    ++stored;
  EXPECT_EQ(stored, 7) << second.err;
  EXPECT_EQ(hvi::load_json_file((out / "failure_transition.json").string())["series"][0]["fit"], fit);
}
