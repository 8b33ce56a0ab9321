#pragma once
// A parametric (one-at-a-time) sensitivity study (issue 6, item 2): a baseline scene and, per
// parameter, a list of values; every value is one run that differs from the baseline in that
// parameter only. Reported: each measurement and its change against the baseline (the % of the
// projectile converted and the residual velocity first), as a table and a bar chart.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report_doc.hpp"
#include "study_run.hpp"

namespace hvi::study {

struct SweepValue {
  std::string label;
  std::vector<std::string> overrides;  // on top of the baseline's
};

struct SweepParameter {
  std::string name;
  std::vector<SweepValue> values;
};

struct SweepSpec {
  std::string name;
  std::string description;
  std::string scene_path;
  std::vector<std::string> overrides;  // the baseline's, applied to every run first
  std::vector<SweepParameter> parameters;
  double max_run_s = 900;
};

// A study document {"study": "sweep", "name", "description", "scene", "set", "max_run_s",
// "parameters": [{"name", "path", "values": [v, ...]} | {"name", "values": [{"label", "set"}]}]}.
SweepSpec sweep_from_json(const nlohmann::json& document, const std::string& path);

// `--param PATH=V1,V2,...` arguments as parameters (one per argument).
std::vector<SweepParameter> parameters_from_args(const std::vector<std::string>& params);

struct SweepPoint {
  std::size_t parameter = 0;
  std::string label;
  StudyRun run;
};

struct SweepStudy {
  SweepSpec spec;
  StudyRun baseline;
  std::vector<SweepPoint> points;
  double wall_s = 0;
  int jobs = 1;
  nlohmann::json machine;
};

// Validates the baseline and every variant (ConfigError naming the field, and which parameter and
// value it came from: nothing has run) and prepares the runs under `out_dir`/runs/.
SweepStudy prepare_sweep(const SweepSpec& spec, const std::string& out_dir);

void run_sweep(SweepStudy& study, int jobs, const std::function<void(const std::string&)>& progress);

nlohmann::json sweep_json(const SweepStudy& study);
std::string sweep_csv(const SweepStudy& study);
// The study's section of a report, from its JSON.
std::vector<Block> sweep_report(const nlohmann::json& document, const std::string& svg_path, int heading_level = 2);
std::string sweep_svg(const SweepStudy& study);

}  // namespace hvi::study
