// `hvi study ...`: the command line over the studies of study/ (docs/studies.md). Every input is
// checked, and every run's scene validated, before anything runs or is written: bad input exits 2
// with one line naming the field.
#include "study.hpp"

#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>

#include "atomic_write.hpp"
#include "cli_options.hpp"
#include "config_error.hpp"
#include "convergence.hpp"
#include "critical_diameter.hpp"
#include "failure_transition_study.hpp"
#include "json_reader.hpp"
#include "machine_info.hpp"
#include "scene_variant.hpp"
#include "stability_cases.hpp"
#include "study_config.hpp"
#include "study_report.hpp"
#include "sweep.hpp"

namespace hvi::cli {

const char* const study_help =
    "study: error against run time and numerical stability (docs/studies.md).\n"
    "  hvi study convergence SCENE.json|STUDY.json [--sizes 1,0.5,0.25,0.125] [--set k=v ...] [--name N]\n"
    "        [--out DIR] [--jobs N] [--max-run-s S] [--json]\n"
    "    a mesh-refinement series (>= 4 sizes): per measurement the error against experiment (Piekutowski\n"
    "    reference), against the finest run and against the Richardson limit (observed order, GCI), beside\n"
    "    wall time and us per element per cycle. Writes DIR/convergence.{json,csv,svg,md}.\n"
    "  hvi study sweep SCENE.json|STUDY.json [--param PATH=V1,V2,... ...] [--set k=v ...] [--name N]\n"
    "        [--out DIR] [--jobs N] [--max-run-s S] [--json]\n"
    "    one-at-a-time sensitivity: each value one run, changes against the baseline (table + bar chart).\n"
    "    A PATH below a part's material (projectile.material.density_kg_m3) inlines the named material.\n"
    "    Writes DIR/sweep.{json,csv,svg,md}.\n"
    "  hvi study critical STUDY.json [--db FILE] [--out DIR] [--jobs N] [--json]\n"
    "    the critical diameter of a campaign (campaign/) at each mesh size. Writes\n"
    "    DIR/critical_diameter.{json,svg,md}; runs are stored in --db (default DIR/campaigns.db).\n"
    "  hvi study transition STUDY.json [--db FILE] [--out DIR] [--jobs N] [--json]\n"
    "    at one velocity, a campaign's run at every diameter of a grid on each mesh size, and per size the\n"
    "    logistic fit of failure against diameter: d50, its 90% interval, the 10-90% width, where both\n"
    "    verdicts occur. Writes DIR/failure_transition.{json,svg,md}; runs are stored in --db.\n"
    "  hvi study stability [--case ID ...] [--out DIR] [--jobs N] [--json]\n"
    "    the stability suite (the cases of ctest -R Stability). Writes DIR/stability.{json,md}.\n"
    "  hvi study report [--dir DIR] [--out DIR]\n"
    "    collects every study under DIR (default docs/studies) into DIR/report.md and report.html.\n"
    "Defaults: --out out/study/<name>, --jobs 1 (wall times are comparable only one run at a time).\n";

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hvi::study;

constexpr int exit_ok = 0, exit_run_error = 1, exit_bad_input = 2;

std::mutex stderr_mutex;
void progress_line(const std::string& line) {
  const std::lock_guard<std::mutex> lock(stderr_mutex);
  std::cerr << line << std::endl;
}

// The options every study command shares.
struct CommonArgs {
  std::string input;
  std::vector<std::string> overrides, params;
  std::string sizes, name, out_dir, db, dir;
  std::vector<std::string> cases;
  int jobs = 1;
  double max_run_s = 0;
  bool json = false;
};

// `allowed` lists the options this subcommand takes.
CommonArgs parse(const std::vector<std::string>& args, const std::string& command, const std::set<std::string>& allowed,
                 bool takes_input) {
  CommonArgs a;
  OptionCursor o(args, "study " + command);
  const auto ok = [&](const char* name) {
    if (!o.is(name)) return false;
    if (!allowed.count(name)) o.unknown();
    return true;
  };
  while (o.next()) {
    if (ok("--set")) a.overrides.push_back(o.value());
    else if (ok("--param")) a.params.push_back(o.value());
    else if (ok("--sizes")) a.sizes = o.value();
    else if (ok("--name")) a.name = o.value();
    else if (ok("--out")) a.out_dir = o.non_empty_value();
    else if (ok("--db")) a.db = o.non_empty_value();
    else if (ok("--dir")) a.dir = o.non_empty_value();
    else if (ok("--case")) a.cases.push_back(o.value());
    else if (ok("--jobs")) a.jobs = o.positive_int(256);
    else if (ok("--max-run-s")) a.max_run_s = o.positive_seconds(86400);
    else if (o.is_flag("--json") && allowed.count("--json")) a.json = true;
    else if (o.is_option()) o.unknown();
    else if (takes_input && a.input.empty()) a.input = o.arg();
    else throw ConfigError(o.arg(), "unexpected argument for hvi study " + command);
  }
  if (takes_input && a.input.empty()) throw ConfigError("SCENE.json", "missing (hvi study " + command + " FILE ...)");
  if (!a.name.empty() && !is_plain_name(a.name))
    throw ConfigError("--name", "must be 1-100 letters, digits, '.', '_', '-' (got \"" + a.name + "\")");
  return a;
}

void make_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError("--out", "cannot create directory " + dir.string() + ": " + ec.message());
}

json read_input(const std::string& path) { return load_json_file(path); }

int bad_input(const ConfigError& e) {
  std::cerr << "hvi: error: " << e.what() << "\n";
  return exit_bad_input;
}

// A study's output files, by name under its --out folder.
using OutputFiles = std::vector<std::pair<std::string, std::string>>;

// Writes every output file atomically; false (after saying why) when one could not be written.
bool write_outputs(const fs::path& out, const OutputFiles& files) {
  try {
    for (const auto& [name, text] : files) write_atomically(out / name, text);
    return true;
  } catch (const std::exception& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return false;
  }
}

// The study's document on stdout with --json, else its report as Markdown.
void print_result(const json& doc, bool as_json, const std::vector<Block>& report) {
  if (as_json) std::cout << doc.dump(2) << std::endl;
  else std::cout << render_markdown(report);
}

// ---- convergence ---------------------------------------------------------------------------

int convergence(const std::vector<std::string>& args) {
  ConvergenceStudy study;
  CommonArgs a;
  fs::path out;
  try {
    a = parse(args, "convergence", {"--set", "--sizes", "--name", "--out", "--jobs", "--max-run-s", "--json"}, true);
    const json input = read_input(a.input);
    ConvergenceSpec spec;
    if (is_study_document(input)) {
      spec = convergence_from_json(input, a.input);
    } else {
      spec.scene_path = a.input;
      spec.name = fs::path(a.input).stem().string() + "-convergence";
    }
    spec.overrides.insert(spec.overrides.end(), a.overrides.begin(), a.overrides.end());
    if (!a.sizes.empty()) spec.sizes_mm = parse_sizes(a.sizes, "--sizes", kMinConvergenceSizes);
    if (!a.name.empty()) spec.name = a.name;
    if (a.max_run_s > 0) spec.max_run_s = a.max_run_s;
    out = a.out_dir.empty() ? fs::path("out") / "study" / spec.name : fs::path(a.out_dir);
    study = prepare_convergence(spec, "");  // validates every size before anything is written
    make_dir(out);
    for (StudyRun& run : study.runs) run.out_dir = out / "runs" / run.id;
  } catch (const ConfigError& e) {
    return bad_input(e);
  }
  std::cerr << "study convergence " << study.spec.name << ": " << study.runs.size() << " mesh sizes, " << a.jobs
            << " at a time, into " << out.string() << "\n";
  run_convergence(study, a.jobs, progress_line);
  const json doc = convergence_json(study);
  if (!write_outputs(out, {{"convergence.json", doc.dump(2) + "\n"},
                           {"convergence.csv", convergence_csv(study)},
                           {"convergence.svg", convergence_svg(study)},
                           {"convergence.md", render_markdown(convergence_report(doc, "convergence.svg", 1))}}))
    return exit_run_error;
  print_result(doc, a.json, convergence_report(doc, "", 1));
  bool all_ok = true;
  for (const StudyRun& run : study.runs) all_ok = all_ok && run.result.status == RunStatus::ok;
  return all_ok ? exit_ok : exit_run_error;
}

// ---- sweep ---------------------------------------------------------------------------------

int sweep(const std::vector<std::string>& args) {
  SweepStudy study;
  CommonArgs a;
  fs::path out;
  try {
    a = parse(args, "sweep", {"--set", "--param", "--name", "--out", "--jobs", "--max-run-s", "--json"}, true);
    const json input = read_input(a.input);
    SweepSpec spec;
    if (is_study_document(input)) {
      spec = sweep_from_json(input, a.input);
    } else {
      spec.scene_path = a.input;
      spec.name = fs::path(a.input).stem().string() + "-sweep";
      if (a.params.empty())
        throw ConfigError("--param", "a sweep of a scene needs at least one --param PATH=V1,V2,...");
    }
    const std::vector<SweepParameter> extra = parameters_from_args(a.params);
    spec.parameters.insert(spec.parameters.end(), extra.begin(), extra.end());
    spec.overrides.insert(spec.overrides.end(), a.overrides.begin(), a.overrides.end());
    if (!a.name.empty()) spec.name = a.name;
    if (a.max_run_s > 0) spec.max_run_s = a.max_run_s;
    out = a.out_dir.empty() ? fs::path("out") / "study" / spec.name : fs::path(a.out_dir);
    study = prepare_sweep(spec, "");
    make_dir(out);
    study.baseline.out_dir = out / "runs" / study.baseline.id;
    for (SweepPoint& p : study.points) p.run.out_dir = out / "runs" / p.run.id;
  } catch (const ConfigError& e) {
    return bad_input(e);
  }
  std::cerr << "study sweep " << study.spec.name << ": " << study.points.size() + 1 << " runs, " << a.jobs
            << " at a time, into " << out.string() << "\n";
  run_sweep(study, a.jobs, progress_line);
  const json doc = sweep_json(study);
  if (!write_outputs(out, {{"sweep.json", doc.dump(2) + "\n"},
                           {"sweep.csv", sweep_csv(study)},
                           {"sweep.svg", sweep_svg(study)},
                           {"sweep.md", render_markdown(sweep_report(doc, "sweep.svg", 1))}}))
    return exit_run_error;
  print_result(doc, a.json, sweep_report(doc, "", 1));
  bool all_ok = study.baseline.result.status == RunStatus::ok;
  for (const SweepPoint& p : study.points) all_ok = all_ok && p.run.result.status == RunStatus::ok;
  return all_ok ? exit_ok : exit_run_error;
}

// ---- critical diameter ---------------------------------------------------------------------

int critical(const std::vector<std::string>& args) {
  CriticalDiameterStudy study;
  CommonArgs a;
  fs::path out;
  std::string db;
  try {
    a = parse(args, "critical", {"--db", "--out", "--jobs", "--json", "--name"}, true);
    const json input = read_input(a.input);
    if (!is_study_document(input))
      throw ConfigError(a.input, "needs a study document {\"study\": \"critical_diameter\", \"campaign\": ...}");
    CriticalDiameterSpec spec = critical_diameter_from_json(input, a.input);
    if (!a.name.empty()) spec.name = a.name;
    out = a.out_dir.empty() ? fs::path("out") / "study" / spec.name : fs::path(a.out_dir);
    study = prepare_critical_diameter(spec);
    make_dir(out);
    db = a.db.empty() ? (out / "campaigns.db").string() : a.db;
  } catch (const ConfigError& e) {
    return bad_input(e);
  }
  std::cerr << "study critical " << study.spec.name << ": " << study.campaigns.size() << " mesh sizes, " << a.jobs
            << " at a time, store " << db << "\n";
  try {
    run_critical_diameter(study, db, a.jobs, progress_line);
  } catch (const std::exception& e) {  // the store could not be opened
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_run_error;
  }
  const json doc = critical_diameter_json(study);
  if (!write_outputs(
          out, {{"critical_diameter.json", doc.dump(2) + "\n"},
                {"critical_diameter.svg", critical_diameter_svg(doc)},
                {"critical_diameter.md", render_markdown(critical_diameter_report(doc, "critical_diameter.svg", 1))}}))
    return exit_run_error;
  print_result(doc, a.json, critical_diameter_report(doc, "", 1));
  for (const json& row : doc["series"])
    if (row["state"] != "done") return exit_run_error;
  return exit_ok;
}

// ---- failure transition --------------------------------------------------------------------

int transition(const std::vector<std::string>& args) {
  FailureTransitionStudy study;
  CommonArgs a;
  fs::path out;
  std::string db;
  try {
    a = parse(args, "transition", {"--db", "--out", "--jobs", "--json", "--name"}, true);
    const json input = read_input(a.input);
    if (!is_study_document(input))
      throw ConfigError(a.input, "needs a study document {\"study\": \"failure_transition\", \"campaign\": ...}");
    FailureTransitionSpec spec = failure_transition_from_json(input, a.input);
    if (!a.name.empty()) spec.name = a.name;
    out = a.out_dir.empty() ? fs::path("out") / "study" / spec.name : fs::path(a.out_dir);
    study = prepare_failure_transition(spec);
    make_dir(out);
    db = a.db.empty() ? (out / "campaigns.db").string() : a.db;
  } catch (const ConfigError& e) {
    return bad_input(e);
  }
  std::cerr << "study transition " << study.spec.name << ": " << study.campaigns.size() << " mesh sizes x "
            << study.spec.diameters_mm.size() << " diameters, " << a.jobs << " at a time, store " << db << "\n";
  try {
    run_failure_transition(study, db, a.jobs, progress_line);
  } catch (const std::exception& e) {  // the store could not be opened
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_run_error;
  }
  const json doc = failure_transition_json(study);
  if (!write_outputs(out, {{"failure_transition.json", doc.dump(2) + "\n"},
                           {"failure_transition.svg", failure_transition_svg(doc)},
                           {"failure_transition.md",
                            render_markdown(failure_transition_report(doc, "failure_transition.svg", 1))}}))
    return exit_run_error;
  print_result(doc, a.json, failure_transition_report(doc, "", 1));
  for (const json& row : doc["series"])
    if (row["errors"] != 0) return exit_run_error;
  return exit_ok;
}

// ---- stability -----------------------------------------------------------------------------

int stability(const std::vector<std::string>& args) {
  CommonArgs a;
  fs::path out;
  std::vector<StabilityCase> cases;
  std::vector<StudyRun> runs;
  try {
    a = parse(args, "stability", {"--case", "--out", "--jobs", "--json"}, false);
    for (const std::string& id : a.cases) {
      try {
        cases.push_back(stability_case(id));
      } catch (const std::out_of_range&) {
        std::string known;
        for (const StabilityCase& c : stability_cases()) known += (known.empty() ? "" : ", ") + c.id;
        throw ConfigError("--case", "unknown case \"" + id + "\" (known: " + known + ")");
      }
    }
    if (cases.empty()) cases = stability_cases();
    out = a.out_dir.empty() ? fs::path("out") / "study" / "stability" : fs::path(a.out_dir);
    for (const StabilityCase& c : cases) runs.push_back(prepare_stability_run(c));
    make_dir(out);
    for (StudyRun& run : runs) run.out_dir = out / "runs" / run.id;
  } catch (const ConfigError& e) {
    return bad_input(e);
  }
  std::cerr << "study stability: " << cases.size() << " cases, " << a.jobs << " at a time, into " << out.string()
            << "\n";
  const double wall = execute_all(runs, a.jobs, progress_line);
  const json doc = stability_json(cases, runs, wall, machine_info());
  if (!write_outputs(
          out, {{"stability.json", doc.dump(2) + "\n"}, {"stability.md", render_markdown(stability_report(doc, 1))}}))
    return exit_run_error;
  print_result(doc, a.json, stability_report(doc, 1));
  return doc["passed"] == doc["total"] ? exit_ok : exit_run_error;
}

// ---- report --------------------------------------------------------------------------------

int report(const std::vector<std::string>& args) {
  CommonArgs a;
  CollectedReport collected;
  fs::path dir, out;
  try {
    a = parse(args, "report", {"--dir", "--out"}, false);
    dir = a.dir.empty() ? fs::path("docs") / "studies" : fs::path(a.dir);
    out = a.out_dir.empty() ? dir : fs::path(a.out_dir);
    make_dir(out);
    collected = collect_report(dir, out);
    if (collected.found.empty())
      throw ConfigError(dir.string(), "holds no study results (convergence.json, sweep.json, ...)");
  } catch (const ConfigError& e) {
    return bad_input(e);
  }
  if (!write_outputs(out, {{"report.md", render_markdown(collected.blocks)},
                           {"report.html", render_html(collected.html_blocks, "hvi studies")}}))
    return exit_run_error;
  std::cout << "report of " << collected.found.size() << " studies: " << (out / "report.md").string() << ", "
            << (out / "report.html").string() << "\n";
  return exit_ok;
}

}  // namespace

int command_study(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? std::cerr : std::cout) << study_help;
    return args.empty() ? exit_bad_input : exit_ok;
  }
  const std::string& sub = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (sub == "convergence") return convergence(rest);
  if (sub == "sweep") return sweep(rest);
  if (sub == "critical") return critical(rest);
  if (sub == "transition") return transition(rest);
  if (sub == "stability") return stability(rest);
  if (sub == "report") return report(rest);
  std::cerr << "hvi: error: study " << sub
            << ": unknown study (convergence, sweep, critical, transition, stability, report)\n";
  return exit_bad_input;
}

}  // namespace hvi::cli
