#pragma once
// What machine a study ran on: the report states wall times beside it (a time means nothing
// without the CPU, the core count and the build).
#include <string>

#include <nlohmann/json.hpp>

namespace hvi::study {

// {"cpu", "hardware_threads", "os", "compiler", "build", "hvi_version", "date_utc"}
nlohmann::json machine_info();

// " on <cpu> (<n> threads)" for a sentence about wall times; empty when unknown.
std::string machine_text(const nlohmann::json& machine);

}  // namespace hvi::study
