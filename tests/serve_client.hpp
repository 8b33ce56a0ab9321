#pragma once
// Shared by the tests of `hvi serve` (test_server.cpp, test_http_hardening.cpp): the server as a
// child process on a free loopback port, HTTP requests to it (through cpp-httplib's client, or as
// raw bytes for what a client would refuse to send), and the small scenes and campaigns they submit.
#include <gtest/gtest.h>
#include <httplib.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace hvi::serve_test {

using nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline const std::string source_dir = HVI_SOURCE_DIR;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A fresh folder per test, removed afterwards.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("hvi_test_server_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// `hvi serve` as a child process. The port is the one it prints on stdout (it binds port 0).
class ServeProcess {
 public:
  ServeProcess(const std::string& db, const fs::path& log, std::vector<std::string> extra = {}) : log_(log) {
    std::vector<std::string> args = {HVI_BINARY, "serve", "--db", db, "--port", "0"};
    args.insert(args.end(), extra.begin(), extra.end());
    int out[2];
    if (::pipe(out) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      const int err = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      ::dup2(err, STDERR_FILENO);
      ::close(out[0]);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(out[1]);
    // The first stdout line: "hvi serve: listening on http://127.0.0.1:PORT (...)".
    std::string line;
    pollfd p{out[0], POLLIN, 0};
    const auto start = Clock::now();
    while (line.find('\n') == std::string::npos && seconds_since(start) < 30) {
      if (::poll(&p, 1, 200) <= 0) continue;
      char buffer[256];
      const ssize_t n = ::read(out[0], buffer, sizeof buffer);
      if (n <= 0) break;
      line.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(out[0]);
    std::smatch m;
    if (!std::regex_search(line, m, std::regex(R"(listening on http://127\.0\.0\.1:(\d+))")))
      throw std::runtime_error("hvi serve did not start: '" + line + "'; log: " + read_text(log));
    port_ = std::stoi(m[1]);
  }
  ~ServeProcess() { kill(SIGKILL); }

  int port() const { return port_; }
  std::string log() const { return read_text(log_); }
  bool alive() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }

  // Sends the signal and reaps the process; returns its wait status.
  int kill(int signal) {
    if (pid_ <= 0) return 0;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  int port_ = 0;
};

struct Reply {
  int status = 0;  // 0: no answer at all (body says why)
  std::string body;
  std::string content_type;
  httplib::Headers headers;
  json doc() const { return json::parse(body, nullptr, false); }
};

inline Reply reply_of(const httplib::Result& r) {
  Reply out;
  if (!r) {
    out.body = "no answer: " + httplib::to_string(r.error());
    return out;
  }
  out.status = r->status;
  out.body = r->body;
  out.content_type = r->get_header_value("Content-Type");
  out.headers = r->headers;
  return out;
}

inline httplib::Client client(int port) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(5, 0);
  c.set_read_timeout(30, 0);
  return c;
}

inline Reply get(int port, const std::string& path) { return reply_of(client(port).Get(path.c_str())); }
inline Reply post(int port, const std::string& path, const std::string& body, const httplib::Headers& headers = {}) {
  return reply_of(client(port).Post(path.c_str(), headers, body, "application/json"));
}
inline Reply del(int port, const std::string& path, const httplib::Headers& headers = {}) {
  return reply_of(client(port).Delete(path.c_str(), headers));
}

// A client socket of our own, for bytes an HTTP client would refuse to send and for clients that
// stall on purpose. `from` is the source address: any of 127/8 is this machine, so a test can be
// two submitters at once.
class RawConnection {
 public:
  explicit RawConnection(int port, const std::string& from = "127.0.0.1") {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in source{}, server{};
    source.sin_family = server.sin_family = AF_INET;
    ::inet_pton(AF_INET, from.c_str(), &source.sin_addr);
    ::inet_pton(AF_INET, "127.0.0.1", &server.sin_addr);
    server.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&source), sizeof source) != 0 ||
        ::connect(fd_, reinterpret_cast<sockaddr*>(&server), sizeof server) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RawConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool connected() const { return fd_ >= 0; }
  bool send(const std::string& bytes) {
    return fd_ >= 0 && ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
  }
  // The next whole answer (its head and a Content-Length body), or what came before the server
  // closed the connection or timeout_s passed; bytes past the answer stay for the next call.
  std::string answer(double timeout_s = 5) {
    const auto start = Clock::now();
    while (true) {
      const std::size_t end = pending_.find("\r\n\r\n");
      if (end != std::string::npos) {
        std::smatch m;
        const std::string head = pending_.substr(0, end);
        const std::size_t length =
            std::regex_search(head, m, std::regex("Content-Length: (\\d+)")) ? std::stoul(m[1]) : 0;
        if (pending_.size() >= end + 4 + length) {
          std::string whole = pending_.substr(0, end + 4 + length);
          pending_.erase(0, whole.size());
          return whole;
        }
      }
      if (seconds_since(start) >= timeout_s || !receive(timeout_s - seconds_since(start))) break;
    }
    std::string partial;
    partial.swap(pending_);
    return partial;
  }
  // Whether the server closes the connection within timeout_s; what it sent meanwhile goes to
  // `received` (a refusal before the close, say).
  bool closed_by_server(double timeout_s, std::string* received = nullptr) {
    const auto start = Clock::now();
    bool closed = false;
    while (!closed && seconds_since(start) < timeout_s) closed = !receive(timeout_s - seconds_since(start)) && !open_;
    if (received) *received += pending_;
    pending_.clear();
    return closed;
  }

 private:
  // Waits up to timeout_s for bytes; false when none came (open_ is false once the server closed).
  bool receive(double timeout_s) {
    if (fd_ < 0 || !open_) return false;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, std::max(1, static_cast<int>(timeout_s * 1000))) <= 0) return false;
    char buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n <= 0) {
      open_ = false;
      return false;
    }
    pending_.append(buffer, static_cast<std::size_t>(n));
    return true;
  }
  int fd_ = -1;
  bool open_ = true;
  std::string pending_;
};

// One exchange on a fresh connection: the answer (see RawConnection::answer), or "" without
// `await_answer`, when it hangs up right after sending.
inline std::string raw_exchange(int port, const std::string& bytes, bool await_answer = true,
                                const std::string& from = "127.0.0.1") {
  RawConnection c(port, from);
  c.send(bytes);
  return await_answer ? c.answer() : "";
}

// The Host header a client of this server sends.
inline std::string host_header(int port) { return "Host: 127.0.0.1:" + std::to_string(port) + "\r\n"; }

inline int raw_status(const std::string& answer) {
  std::smatch m;
  return std::regex_search(answer, m, std::regex(R"(^HTTP/1\.[01] (\d{3}))")) ? std::stoi(m[1]) : 0;
}

// Polls GET path until its "state" is one of `final_states` or the time is up; returns the last doc.
inline json wait_for_state(int port, const std::string& path, const std::set<std::string>& final_states,
                           std::chrono::seconds timeout) {
  const auto start = Clock::now();
  json doc;
  while (seconds_since(start) < timeout.count()) {
    const Reply r = get(port, path);
    if (r.status == 200) {
      doc = r.doc();
      if (final_states.count(doc.value("state", ""))) return doc;
    }
    std::this_thread::sleep_for(100ms);
  }
  return doc;
}

// Runs a command line; returns its exit status and stdout.
inline std::pair<int, std::string> run_command(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return {-1, ""};
  std::string out;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline json monolithic_scene() { return json::parse(read_text(source_dir + "/configs/scenes/monolithic.json")); }

// The small real campaign: the monolithic shield on a 1 mm mesh (the projectile is never refined),
// two velocities, a 1 mm tolerance on [1, 4] mm: four runs or so, well under a second of solving.
inline json tiny_campaign(const std::string& name) {
  json shield = monolithic_scene();
  shield["mesh"]["size_mm"] = 1.0;
  return {{"name", name},
          {"shield", shield},
          {"velocities_km_s", {3, 6}},
          {"diameter_bracket_mm", {1, 4}},
          {"tolerance_mm", 1.0},
          {"projectile_elements_per_diameter", 0}};
}

// One scene for POST /api/runs: the monolithic shield, coarse, at the given diameter.
inline json small_run(double diameter_mm) {
  json scene = monolithic_scene();
  scene["mesh"]["size_mm"] = 1.0;
  scene["projectile"]["diameter_mm"] = diameter_mm;
  scene["projectile"]["velocity_km_s"] = 5.0;
  scene["output"]["pictures"] = false;
  return scene;
}

// Runs that take seconds each whatever the solver makes of an impact: the projectile is still in
// free flight when the run ends (40 mm from the plate at 0.5-0.6 km/s, 30 us of a 0.05 mm mesh, about
// 3 s a run), so each search ends at the bracket's upper end after one run (no failure) and the
// campaign is one run per velocity.
inline json slow_campaign(const std::string& name) {
  json shield = monolithic_scene();
  shield["mesh"]["size_mm"] = 0.05;
  shield["mesh"]["growth"] = 1.3;
  shield["projectile"]["gap_mm"] = 40;
  shield["time"] = {{"relative_to", "start"}, {"end_us", 30}};
  return {{"name", name},
          {"shield", shield},
          {"velocities_km_s", {0.5, 0.52, 0.54, 0.56, 0.58, 0.6}},
          {"diameter_bracket_mm", {0.5, 1.5}},
          {"tolerance_mm", 0.1},
          {"projectile_elements_per_diameter", 0}};
}

}  // namespace hvi::serve_test
