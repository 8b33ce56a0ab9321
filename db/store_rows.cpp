#include "store_rows.hpp"

#include "json_document.hpp"

namespace hvi::store_rows {

using nlohmann::json;

std::string dump(const json& value) { return value.dump(-1, ' ', false, json::error_handler_t::replace); }

json parse_column(const Statement& row, int column, std::string_view what) {
  if (row.is_null(column)) return nullptr;
  try {
    return parse_json_document(row.column_text(column));
  } catch (const ConfigError& e) {
    // The store wrote this column as JSON itself: text that does not read back is damage.
    throw StoreDamaged("stored " + std::string(what) + " does not read as JSON: " + e.what());
  }
}

void bind_text_or_null(Statement& statement, int index, const std::string& text) {
  if (text.empty()) statement.bind(index, nullptr);
  else statement.bind(index, text);
}

void bind_json_or_null(Statement& statement, int index, const json& value) {
  if (value.is_null()) statement.bind(index, nullptr);
  else statement.bind(index, dump(value));
}

StoredRun read_run(const Statement& row, int first) {
  StoredRun run;
  run.id = row.column_int(first + 0);
  run.input_hash = row.column_text(first + 1);
  run.input = parse_column(row, first + 2, "runs.input_json");
  run.solver_version = row.column_text(first + 3);
  run.status = row.column_text(first + 4);
  run.error = row.column_text(first + 5);
  run.outcome = row.column_text(first + 6);
  run.evidence = parse_column(row, first + 7, "runs.evidence_json");
  run.measurements = parse_column(row, first + 8, "runs.measurements_json");
  run.result = parse_column(row, first + 9, "runs.result_json");
  run.wall_s = row.column_double(first + 10);
  run.created_at = row.column_text(first + 11);
  return run;
}

std::string sql(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (const std::string_view part : parts) out += part;
  return out;
}

}  // namespace hvi::store_rows
