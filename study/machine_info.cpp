#include "machine_info.hpp"

#include <sys/utsname.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <string>
#include <thread>

namespace hvi::study {

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

}  // namespace

nlohmann::json machine_info() {
  utsname u{};
  std::string os = "unknown";
  if (uname(&u) == 0) os = std::string(u.sysname) + " " + u.release + " " + u.machine;
#ifdef NDEBUG
  const char* build = "optimised (NDEBUG)";
#else
  const char* build = "debug (assertions on)";
#endif
  return {{"cpu", cpu_model()},
          {"hardware_threads", std::thread::hardware_concurrency()},
          {"os", os},
          {"compiler", std::string("g++ ") + __VERSION__},
          {"build", build},
          {"hvi_version", HVI_VERSION},
          {"date_utc", utc_now()}};
}

std::string machine_text(const nlohmann::json& machine) {
  if (!machine.is_object() || !machine.contains("cpu") || !machine["cpu"].is_string()) return "";
  std::string text = " on " + machine["cpu"].get<std::string>();
  if (machine.contains("hardware_threads") && machine["hardware_threads"].is_number())
    text += " (" + std::to_string(machine["hardware_threads"].get<int>()) + " hardware threads)";
  return text;
}

}  // namespace hvi::study
