// `hvi campaign` and `hvi ble` (SPEC §6, §8): run or resume a ballistic-limit campaign into the
// store, and print the stored curves.
#include "campaign_commands.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "atomic_write.hpp"
#include "ble_report.hpp"
#include "campaign_runner.hpp"
#include "campaign_spec.hpp"
#include "cli_options.hpp"
#include "executor_options.hpp"
#include "run_cost.hpp"
#include "run_store.hpp"
#include "solver_build.hpp"

namespace hvi::cli {

const char* const campaign_help =
    "campaign: for each velocity of CAMPAIGN.json (docs/campaign-format.md) finds the critical\n"
    "diameter by simulation (probe from the Christiansen estimate, then bisection), N velocities at a\n"
    "time (--jobs, default: cores), storing every run in the SQLite file (--db, default hvi.db).\n"
    "Runs already stored with the same resolved input, material data and solver build are reused;\n"
    "the same document run again resumes its campaign (after a kill too), unless another solver\n"
    "build made its steps: then a new campaign starts and the old one stays in the store.\n"
    "Progress on stderr; the BLE table on stdout; the\n"
    "curve also in DIR/ble.json and DIR/ble.svg (--out, default out/campaign/<name>).\n"
    "--mesh-check (the document's \"mesh_check\": true): after each velocity's search, reruns its\n"
    "bracket ends d_no_fail and d_fail at half the shield mesh (projectile by the same rule) and\n"
    "shows per velocity their outcomes there and mesh_sensitive (an end's verdict changed: d_c moves\n"
    "with the mesh by at least the bracket); its runs are stored and reused like the others.\n"
    "--transition-scan (the document's \"transition_scan\": true, or {\"points\": n, \"half_width_pct\": w}):\n"
    "after each velocity's search, runs n diameters (default 9) evenly over d_c ± w% (default 20)\n"
    "and shows per velocity d50, the diameter where failure is as likely as not, fitted to every run\n"
    "at the velocity, with its 90% interval and the zone where the verdicts mix\n"
    "(docs/campaign-format.md, \"Transition scan\").\n"
    "Every velocity is checked before the first run (a bad one is refused, naming it, exit 2), and the\n"
    "campaign is refused when its --jobs largest runs at once would exceed this machine's memory by\n"
    "their estimate, unless --force; --estimate prints the campaign's cost estimate as JSON and exits.\n"
    "Ctrl-C stops the running solves and leaves the campaign cancelled (run the command again to\n"
    "resume). Exit status: 0 done, 1 error or cancelled, 2 bad input or a damaged store.\n"
    "--executor slurm: see below.\n"
    "ble: prints a stored campaign's curve (--campaign ID, default the latest) as a table, or as\n"
    "JSON with --json; --svg FILE writes the plot. It only reads: the store is opened read-only, so a\n"
    "file this user cannot write is read. Exit status 0, 2 when there is no such campaign or the store\n"
    "is damaged.\n";

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int exit_ok = 0, exit_failed = 1, exit_bad_input = 2;

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted.store(true); }

// What the cluster's jobs cost beyond their solves: one line for stderr.
std::string slurm_summary(const SlurmExecutor& executor) {
  const SlurmExecutor::Stats s = executor.stats();
  std::vector<double> overhead = s.overhead_s;
  std::sort(overhead.begin(), overhead.end());
  std::string line = "slurm: " + std::to_string(s.jobs_submitted) + " jobs submitted, " +
                     std::to_string(s.jobs_adopted) + " followed from an earlier manager, " +
                     std::to_string(s.resubmitted) + " submitted again after a node loss, " +
                     std::to_string(s.results_ingested) + " results stored";
  if (!overhead.empty()) {
    char text[128];
    std::snprintf(text, sizeof text, "; overhead per job beyond its solve: median %.2f s, max %.2f s",
                  overhead[overhead.size() / 2], overhead.back());
    line += text;
  }
  return line + "\n";
}

}  // namespace

int command_campaign(const std::vector<std::string>& args) {
  std::string path, db = "hvi.db", out_dir;
  std::vector<std::string> overrides;
  int jobs = 0;
  bool mesh_check = false, transition_scan = false, force = false, estimate = false;
  ExecutorArgs executor_args;
  std::unique_ptr<RunExecutor> executor;
  std::mutex err_mutex;  // whole lines on stderr from every worker
  CampaignSpec spec;
  try {
    OptionCursor o(args, "campaign");
    while (o.next()) {
      if (o.is("--db")) db = o.value();
      else if (o.is("--jobs")) jobs = o.positive_int(256);
      else if (o.is("--set")) overrides.push_back(o.value());
      else if (o.is("--out")) out_dir = o.value();
      else if (o.is_flag("--mesh-check")) mesh_check = true;
      else if (o.is_flag("--transition-scan")) transition_scan = true;
      else if (o.is_flag("--force")) force = true;
      else if (o.is_flag("--estimate")) estimate = true;
      else if (take_executor_option(o, executor_args)) continue;
      else if (o.is_option()) o.unknown();
      else if (path.empty()) path = o.arg();
      else throw ConfigError(o.arg(), "unexpected argument (one campaign file)");
    }
    if (path.empty()) throw ConfigError("CAMPAIGN.json", "missing (hvi campaign CAMPAIGN.json ...)");
    if (db.empty()) throw ConfigError("--db", "must not be empty");
    // The flag is the document's field, so a campaign asked for either way is the same campaign.
    if (mesh_check) overrides.push_back("mesh_check=true");
    spec = load_campaign(path, overrides);
    // The flag asks for the default grid unless the document (or a --set) already gives one.
    if (transition_scan && !spec.transition_scan) spec.transition_scan = TransitionScanParams{};
    // Runs in flight at once (max_runs_in_flight): their largest side by side.
    const CampaignCost cost = estimate_campaign_cost(spec);
    if (estimate) {
      std::cout << to_json(cost).dump(2) << std::endl;
      return exit_ok;
    }
    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const double at_once = std::min(jobs > 0 ? jobs : cores, max_runs_in_flight(spec));
    // On a cluster the runs are the nodes' memory, not this machine's.
    if (const auto too_big = beyond_machine_memory(at_once * cost.run_memory_bytes);
        too_big && !force && executor_args.kind == "local")
      throw ConfigError(path, "the campaign's " + std::to_string(static_cast<int>(at_once)) +
                                  " runs at once (--jobs) " + *too_big + " by its estimate (" + describe(cost) +
                                  "); make the shield mesh coarser, lower --jobs, or pass --force");
    if (out_dir.empty()) out_dir = (fs::path("out") / "campaign" / spec.name).string();
    executor = make_executor(executor_args, [&](const std::string& line) {
      std::lock_guard lock(err_mutex);
      std::cerr << line << std::endl;
    });
  } catch (const ConfigError& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_bad_input;
  }

  try {
    RunStore store(db);
    const std::int64_t id = create_or_find_campaign(store, spec);
    // Say when the same document was run before by another solver build (a new campaign then).
    const std::string spec_hash = input_hash(spec.to_json());
    for (const Campaign& c : store.list_campaigns()) {
      if (c.id == id || input_hash(c.spec) != spec_hash) continue;
      std::string builds;
      for (const std::string& b : store.solver_builds_of(c.id)) builds += (builds.empty() ? "" : ", ") + b;
      if (builds.empty()) continue;
      std::cerr << "campaign " << c.id << " has the same document, made by solver build " << builds
                << "; this build is " << solver_build() << ", so its runs are not reused\n";
    }
    std::cerr << "campaign " << id << " (" << spec.name << "): " << spec.velocities_km_s.size()
              << " velocities, bracket [" << spec.d_lo_mm << ", " << spec.d_hi_mm << "] mm, tolerance "
              << spec.tolerance_mm << " mm, shield mesh " << spec.mesh_rule.shield_mesh_mm << " mm, projectile "
              << projectile_rule_text(spec.mesh_rule);
    if (spec.mesh_check) std::cerr << ", mesh check at " << finer_mesh(spec.mesh_rule).shield_mesh_mm << " mm";
    if (spec.transition_scan)
      std::cerr << ", transition scan of " << spec.transition_scan->points << " diameters over d_c ± "
                << spec.transition_scan->half_width_pct << "%";
    std::cerr << ", store " << db << "\n";
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    CampaignOptions options;
    options.jobs = jobs;
    options.cancel = &interrupted;
    options.progress = [&](const std::string& line) {
      std::lock_guard lock(err_mutex);
      std::cerr << line << std::endl;
    };
    options.executor = executor.get();
    const CampaignState state = run_campaign(store, id, options);
    if (const auto* slurm = dynamic_cast<const SlurmExecutor*>(executor.get())) std::cerr << slurm_summary(*slurm);
    const BleCurve curve = ble_curve(store, id);
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (!ec) {
      write_atomically(fs::path(out_dir) / "ble.json", to_json(curve).dump(2) + "\n");
      write_atomically(fs::path(out_dir) / "ble.svg", ble_plot_svg(curve));
    } else {
      std::cerr << "hvi: warning: cannot create " << out_dir << ": " << ec.message() << "\n";
    }
    std::cout << ble_table(curve);
    if (state == CampaignState::done) {
      if (!ec) std::cerr << "curve written to " << (fs::path(out_dir) / "ble.svg").string() << " and ble.json\n";
      return exit_ok;
    }
    std::cerr << "hvi: campaign " << id << " ended " << to_string(state)
              << (curve.error.empty() ? std::string() : ": " + curve.error)
              << (state == CampaignState::cancelled ? " (run the same command again to resume)" : "") << "\n";
    return exit_failed;
  } catch (const StoreDamaged& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_failed;
  }
}

int command_ble(const std::vector<std::string>& args) {
  std::string db = "hvi.db", svg;
  long long campaign = 0;
  bool as_json = false;
  try {
    OptionCursor o(args, "ble");
    while (o.next()) {
      if (o.is("--db")) db = o.value();
      else if (o.is("--campaign")) campaign = o.positive_int(1 << 30);
      else if (o.is("--json")) as_json = true;
      else if (o.is("--svg")) svg = o.value();
      else if (o.is_option()) o.unknown();
      else throw ConfigError(o.arg(), "unexpected argument");
    }
    if (!fs::exists(db)) throw ConfigError("--db", "no store at " + db);
  } catch (const ConfigError& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_bad_input;
  }
  try {
    RunStore store(db, std::chrono::seconds(30), OpenMode::read_only);  // ble only reads
    if (campaign == 0) {
      const auto all = store.list_campaigns();
      if (all.empty()) {
        std::cerr << "hvi: error: --db: no campaigns stored in " << db << "\n";
        return exit_bad_input;
      }
      campaign = all.back().id;
    } else if (!store.get_campaign(campaign)) {
      std::cerr << "hvi: error: --campaign: no campaign " << campaign << " in " << db << "\n";
      return exit_bad_input;
    }
    const BleCurve curve = ble_curve(store, campaign);
    if (!svg.empty()) write_atomically(svg, ble_plot_svg(curve));
    if (as_json) std::cout << to_json(curve).dump(2) << std::endl;
    else std::cout << ble_table(curve);
    return exit_ok;
  } catch (const StoreDamaged& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "hvi: error: " << e.what() << "\n";
    return exit_failed;
  }
}

}  // namespace hvi::cli
