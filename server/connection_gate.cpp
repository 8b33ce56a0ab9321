#include "connection_gate.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

namespace hvi::server {

struct ConnectionGate::Connection {
  std::uint64_t id = 0;
  int fd = -1;
  std::string peer;
  State state = State::awaiting_head;
  Clock::time_point since;  // when it began to wait for its head: who is dropped first
  Clock::time_point deadline;
  bool has_deadline = true;  // none while on a thread
  bool saw_bytes = false;  // of the head it awaits
  bool has_body = false;  // its head declares a body
  bool reads_body = false;  // on a thread and counted in body_threads_
  bool keep = false;  // on a thread: answered in full, to be kept for the next request
  int requests = 0;  // answered before the current one
  std::size_t drained = 0;  // lingering: bytes read and dropped
};

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr std::uint64_t listen_tag = 0, wake_tag = 1;
// A connection that is closed after an answer is read (and what it sends dropped) for a moment
// first: closing a socket with unread bytes resets it, and a reset can reach the client before it
// has read the answer.
constexpr milliseconds linger_time{1000};
constexpr std::size_t linger_bytes = 4u << 20;
// The gate looks at the deadlines at least this often (a thread sets its own while epoll waits).
constexpr int max_wait_ms = 200;

std::string seconds(milliseconds t) {
  const long long ms = t.count();
  return ms % 1000 == 0 ? std::to_string(ms / 1000) + " s" : std::to_string(ms) + " ms";
}

const char* reason_phrase(int status) {
  switch (status) {
    case 408: return "Request Timeout";
    case 414: return "URI Too Long";
    case 431: return "Request Header Fields Too Large";
    default: return "Service Unavailable";
  }
}

// The client's address, for the log.
std::string peer_of(int fd) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) return "?";
  char text[INET6_ADDRSTRLEN] = "?";
  if (address.ss_family == AF_INET)
    ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(&address)->sin_addr, text, sizeof text);
  else if (address.ss_family == AF_INET6)
    ::inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(&address)->sin6_addr, text, sizeof text);
  return text;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Whether a request head (up to its blank line) says a body follows: a Transfer-Encoding, or a
// Content-Length other than 0. Only the thread reservation goes by it; the framing itself is
// checked on the thread (message_framing.hpp).
bool declares_body(std::string_view head) {
  std::size_t start = head.find("\r\n");  // past the request line
  while (start != std::string_view::npos && start + 2 < head.size()) {
    start += 2;
    const std::size_t end = head.find("\r\n", start);
    const std::string_view line = head.substr(start, end == std::string_view::npos ? end : end - start);
    const std::size_t colon = line.find(':');
    if (colon != std::string_view::npos) {
      const std::string_view name = trimmed(line.substr(0, colon)), value = trimmed(line.substr(colon + 1));
      if (iequals(name, "Transfer-Encoding")) return true;
      if (iequals(name, "Content-Length") && value.find_first_not_of('0') != std::string_view::npos) return true;
    }
    start = end;
  }
  return false;
}

// A refusal of our own, for connections that never reach a thread: the API's JSON error.
std::string refusal(int status, const std::string& message) {
  const std::string body = nlohmann::json{{"error", message}, {"field", "request"}}.dump() + "\n";
  return "HTTP/1.1 " + std::to_string(status) + " " + reason_phrase(status) +
         "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nConnection: close\r\n\r\n" + body;
}

void send_now(int fd, const std::string& bytes) {
  // Non-blocking: a client that does not read its refusal does not get it.
  [[maybe_unused]] const ssize_t sent = ::send(fd, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
}

}  // namespace

// -- Request ----------------------------------------------------------------------------------

int ConnectionGate::Request::socket() const { return connection_.fd; }
const std::string& ConnectionGate::Request::peer() const { return connection_.peer; }

bool ConnectionGate::Request::may_keep_alive() const {
  std::lock_guard lock(gate_.mutex_);
  return !gate_.stopping_ && requests_left() > 0;
}

int ConnectionGate::Request::requests_left() const {
  return gate_.options_.max_requests_per_connection - connection_.requests - 1;
}

void ConnectionGate::Request::body_read() {
  std::lock_guard lock(gate_.mutex_);
  if (connection_.reads_body) {
    connection_.reads_body = false;
    --gate_.body_threads_;
    gate_.work_.notify_all();  // a request with a body may have waited for this thread
  }
}

void ConnectionGate::Request::keep_alive() {
  std::lock_guard lock(gate_.mutex_);
  connection_.keep = true;
}

// -- the gate ---------------------------------------------------------------------------------

ConnectionGate::ConnectionGate(int listen_socket, GateOptions options, Serve serve)
    : listen_socket_(listen_socket),
      options_([&] {
        options.threads = std::max(1, options.threads);
        options.bodyless_reserve = std::clamp(options.bodyless_reserve, 0, options.threads - 1);
        options.max_connections = std::max(1, options.max_connections);
        options.max_requests_per_connection = std::max(1, options.max_requests_per_connection);
        return options;
      }()),
      serve_(std::move(serve)) {
  epoll_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  const int flags = ::fcntl(listen_socket_, F_GETFL);
  epoll_event listen_event{}, wake_event{};
  listen_event.events = wake_event.events = EPOLLIN;
  listen_event.data.u64 = listen_tag;
  wake_event.data.u64 = wake_tag;
  if (epoll_ < 0 || wake_ < 0 || flags < 0 || ::fcntl(listen_socket_, F_SETFL, flags | O_NONBLOCK) != 0 ||
      ::epoll_ctl(epoll_, EPOLL_CTL_ADD, listen_socket_, &listen_event) != 0 ||
      ::epoll_ctl(epoll_, EPOLL_CTL_ADD, wake_, &wake_event) != 0) {
    const std::string reason = std::strerror(errno);
    if (epoll_ >= 0) ::close(epoll_);
    if (wake_ >= 0) ::close(wake_);
    throw std::runtime_error("cannot watch the listening socket: " + reason);
  }
}

ConnectionGate::~ConnectionGate() {
  stop();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  for (const auto& [id, c] : connections_) ::close(c->fd);
  ::close(epoll_);
  ::close(wake_);
}

void ConnectionGate::say(const std::string& line) const {
  if (options_.log) options_.log(line);
}

void ConnectionGate::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t rung = ::write(wake_, &one, sizeof one);
  work_.notify_all();
}

void ConnectionGate::run() {
  std::unique_lock lock(mutex_);
  if (stopping_ || !threads_.empty()) return;
  for (int i = 0; i < options_.threads; ++i) threads_.emplace_back(&ConnectionGate::thread_loop, this);
  std::vector<epoll_event> events(64);
  while (!stopping_) {
    const int wait_ms = next_wait_ms(Clock::now());
    lock.unlock();
    const int n = ::epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), wait_ms);
    const int wait_error = errno;
    lock.lock();
    if (n < 0 && wait_error != EINTR) {
      say(std::string("http: cannot wait for connections: ") + std::strerror(wait_error));
      break;
    }
    for (int i = 0; i < n && !stopping_; ++i) {
      const std::uint64_t tag = events[i].data.u64;
      if (tag == listen_tag) {
        accept_all();
      } else if (tag == wake_tag) {
        std::uint64_t count = 0;
        [[maybe_unused]] const ssize_t got = ::read(wake_, &count, sizeof count);
      } else if (const auto found = connections_.find(tag); found != connections_.end()) {
        Connection& c = *found->second;
        if (c.state == State::awaiting_head) examine_head(c, events[i].events);
        else if (c.state == State::lingering) drain(c);
      }
    }
    expire(Clock::now());
    if (!ready_.empty()) work_.notify_all();
  }

  // Stopping: nothing more is accepted; a body still coming is cut short, answers being made still
  // go out.
  stopping_ = true;
  for (auto it = connections_.begin(); it != connections_.end();) {
    Connection& c = *it->second;
    ++it;
    if (c.state != State::on_thread) close_now(c);
    else ::shutdown(c.fd, SHUT_RD);
  }
  lock.unlock();
  work_.notify_all();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
}

int ConnectionGate::next_wait_ms(Clock::time_point now) const {
  auto wait = milliseconds(max_wait_ms);
  for (const auto& [id, c] : connections_)
    if (c->has_deadline)
      wait = std::min(wait, std::chrono::ceil<milliseconds>(std::max(c->deadline - now, Clock::duration::zero())));
  return static_cast<int>(wait.count());
}

void ConnectionGate::accept_all() {
  while (true) {
    const int fd = ::accept4(listen_socket_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (errno == EMFILE || errno == ENFILE) {
        // Out of descriptors: drop a waiting connection so the next round can take this one.
        say("http: out of file descriptors with " + std::to_string(connections_.size()) + " connections open");
        if (make_room()) continue;
      }
      return;  // EAGAIN: every pending connection is taken
    }
    if (static_cast<int>(connections_.size()) >= options_.max_connections && !make_room()) {
      // Every connection is on a thread or has a request waiting for one: this one is turned away.
      send_now(fd, refusal(503, "the server is serving " + std::to_string(connections_.size()) +
                                    " connections, its limit; try again shortly"));
      ::close(fd);
      continue;
    }
    auto owned = std::make_unique<Connection>();
    Connection& c = *owned;
    c.id = next_id_++;
    c.fd = fd;
    c.peer = peer_of(fd);
    connections_.emplace(c.id, std::move(owned));
    await_head(c, options_.head_timeout);
  }
}

bool ConnectionGate::make_room() {
  Connection* victim = nullptr;
  for (const auto& [id, c] : connections_) {
    // A closing connection first, else the one that has waited longest for its head.
    if (c->state == State::lingering) {
      victim = c.get();
      break;
    }
    if (c->state == State::awaiting_head && (!victim || c->since < victim->since)) victim = c.get();
  }
  if (!victim) return false;
  if (victim->state == State::awaiting_head) {
    say("http: " + victim->peer + " dropped to make room (" + std::to_string(options_.max_connections) +
        " connections open)");
    send_now(victim->fd, refusal(503, "dropped to make room for other clients: send a request head when you connect"));
  }
  close_now(*victim);
  return true;
}

void ConnectionGate::watch(Connection& c) {
  // Edge-triggered: a head that is only peeked at stays readable, and must not wake the gate again
  // until more of it arrives.
  epoll_event event{};
  event.events = EPOLLIN | EPOLLRDHUP | EPOLLET;
  event.data.u64 = c.id;
  if (::epoll_ctl(epoll_, EPOLL_CTL_ADD, c.fd, &event) != 0 && errno == EEXIST)
    ::epoll_ctl(epoll_, EPOLL_CTL_MOD, c.fd, &event);
}

void ConnectionGate::unwatch(Connection& c) { ::epoll_ctl(epoll_, EPOLL_CTL_DEL, c.fd, nullptr); }

void ConnectionGate::await_head(Connection& c, milliseconds timeout) {
  const auto now = Clock::now();
  c.state = State::awaiting_head;
  c.since = now;
  c.deadline = now + timeout;
  c.has_deadline = true;
  c.saw_bytes = false;
  c.has_body = false;
  watch(c);
}

void ConnectionGate::examine_head(Connection& c, std::uint32_t events) {
  // Peeked, not read: the bytes stay on the socket for the thread that parses them.
  std::string buffer(options_.max_head_bytes + 1, '\0');
  const ssize_t n = ::recv(c.fd, buffer.data(), buffer.size(), MSG_PEEK | MSG_DONTWAIT);
  const bool hung_up = events & (EPOLLRDHUP | EPOLLHUP | EPOLLERR);
  if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) || (n < 0 && hung_up)) {
    close_now(c);
    return;
  }
  if (n < 0) return;
  if (!c.saw_bytes) {
    c.saw_bytes = true;
    // A kept-alive connection had the idle time until its next request began: from here, the head.
    if (c.requests > 0) c.deadline = Clock::now() + options_.head_timeout;
  }
  const std::string_view peeked(buffer.data(), static_cast<std::size_t>(n));
  const std::size_t end = peeked.find("\r\n\r\n");
  if (end != std::string_view::npos) {
    c.has_body = declares_body(peeked.substr(0, end));
    to_ready(c);
  } else if (static_cast<std::size_t>(n) > options_.max_head_bytes) {
    if (peeked.find("\r\n") == std::string_view::npos)
      refuse(c, 414, "the request line is over " + std::to_string(options_.max_head_bytes) + " bytes");
    else refuse(c, 431, "the request head is over " + std::to_string(options_.max_head_bytes) + " bytes");
  } else if (hung_up) {
    close_now(c);  // half a head, and the client sends no more
  }
}

void ConnectionGate::to_ready(Connection& c) {
  unwatch(c);
  c.state = State::ready;
  c.deadline = Clock::now() + options_.thread_wait;
  c.has_deadline = true;
  ready_.push_back(c.id);
}

ConnectionGate::Connection* ConnectionGate::next_eligible() {
  const bool room_for_body = body_threads_ < options_.threads - options_.bodyless_reserve;
  for (auto it = ready_.begin(); it != ready_.end();) {
    const auto found = connections_.find(*it);
    if (found == connections_.end() || found->second->state != State::ready) {
      it = ready_.erase(it);  // refused or closed while it waited
      continue;
    }
    if (found->second->has_body && !room_for_body) {
      ++it;
      continue;
    }
    ready_.erase(it);
    return found->second.get();
  }
  return nullptr;
}

void ConnectionGate::thread_loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    Connection* c = nullptr;
    work_.wait(lock, [&] { return stopping_ || (c = next_eligible()) != nullptr; });
    if (stopping_) return;  // a request it took stays ready; run() closes it
    c->state = State::on_thread;
    c->has_deadline = false;
    c->keep = false;
    c->reads_body = c->has_body;
    if (c->reads_body) ++body_threads_;
    lock.unlock();
    Request request(*this, *c);
    try {
      serve_(request);
    } catch (...) {
      // serve_ answers every request itself; whatever escapes ends this connection only.
    }
    lock.lock();
    if (c->reads_body) {
      c->reads_body = false;
      --body_threads_;
    }
    finish(*c);
    work_.notify_all();
  }
}

void ConnectionGate::finish(Connection& c) {
  if (stopping_) {
    close_now(c);
  } else if (c.keep && c.requests + 1 < options_.max_requests_per_connection) {
    ++c.requests;
    await_head(c, options_.keep_alive_timeout);
  } else {
    linger(c);
  }
}

void ConnectionGate::expire(Clock::time_point now) {
  for (auto it = connections_.begin(); it != connections_.end();) {
    Connection& c = *it->second;
    ++it;  // c may be closed (erased) below
    if (!c.has_deadline || c.deadline > now) continue;
    switch (c.state) {
      case State::awaiting_head:
        if (c.requests > 0 && !c.saw_bytes) close_now(c);  // an idle kept-alive connection just ends
        else refuse(c, 408, "no complete request head within " + seconds(options_.head_timeout));
        break;
      case State::ready: refuse(c, 503, "no HTTP thread was free within " + seconds(options_.thread_wait)); break;
      case State::on_thread: break;  // its thread keeps the time (has_deadline is false)
      case State::lingering: close_now(c); break;
    }
  }
}

void ConnectionGate::refuse(Connection& c, int status, const std::string& message) {
  say("http: " + c.peer + " " + std::to_string(status) + ": " + message);
  send_now(c.fd, refusal(status, message));
  linger(c);
}

void ConnectionGate::linger(Connection& c) {
  ::shutdown(c.fd, SHUT_WR);  // the answer, then the end of it
  c.state = State::lingering;
  c.deadline = Clock::now() + linger_time;
  c.has_deadline = true;
  c.drained = 0;
  watch(c);
}

void ConnectionGate::drain(Connection& c) {
  char buffer[16 * 1024];
  while (true) {
    const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || (c.drained += static_cast<std::size_t>(n)) > linger_bytes) {
      close_now(c);  // the client closed too (or sends too much): done
      return;
    }
  }
}

void ConnectionGate::close_now(Connection& c) {
  unwatch(c);
  ::close(c.fd);
  connections_.erase(c.id);  // c is gone
}

}  // namespace hvi::server
