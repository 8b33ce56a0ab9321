#pragma once
// The connections of the HTTP service before, between and around their requests (issue 14): one
// thread accepts and watches every open connection, and a connection gets one of a fixed set of
// HTTP threads only once a whole request head has arrived on it, for that one request. A client that
// connects and sends nothing, trickles its head a byte at a time or idles between keep-alive
// requests holds a socket here, never a thread, and only until its deadline, so a few slow or idle
// clients cannot take the threads that answer everyone else. (cpp-httplib 0.11's own loop gives
// each connection a thread for the connection's whole life, queues the others without bound, and
// times out single reads only, which a byte a second never trips.)
//
// Every limit ends the connection with a JSON error and counts in GateOptions:
// - a request head must arrive within head_timeout (408); between requests a connection may idle
//   keep_alive_timeout and make max_requests_per_connection requests in all;
// - open connections are at most max_connections: at the limit, the one that has waited longest
//   for its head is dropped (503) to make room, so a new client is always heard;
// - a request waits at most thread_wait for a thread (503); requests that carry a body may hold all
//   threads but bodyless_reserve, so slow uploads never take the threads that answer GETs.
// How long the thread itself may take to read the body and write the answer is the serve
// function's to bound (request_stream.hpp).
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace hvi::server {

struct GateOptions {
  int threads = 16;  // requests served at once
  int bodyless_reserve = 4;  // threads only requests without a body may take
  int max_connections = 256;  // open connections, waiting or served
  int max_requests_per_connection = 20;
  std::size_t max_head_bytes = 16 * 1024;  // request line and headers (431 beyond)
  std::chrono::milliseconds head_timeout{5000};
  std::chrono::milliseconds keep_alive_timeout{2000};
  std::chrono::milliseconds thread_wait{10000};
  std::function<void(const std::string&)> log;  // one line per refused connection; may be empty
};

class ConnectionGate {
  struct Connection;

 public:
  // One request on its HTTP thread: the serve function reads it from socket(), answers it and says
  // whether the connection may wait for another.
  class Request {
   public:
    int socket() const;
    const std::string& peer() const;  // the client's address
    bool may_keep_alive() const;  // false on the connection's last allowed request or when stopping
    int requests_left() const;  // after this one
    void body_read();  // the body is in (or there is none): the thread no longer waits on the client
    void keep_alive();  // answered in full: the connection waits for its next request
   private:
    friend class ConnectionGate;
    Request(ConnectionGate& gate, Connection& connection) : gate_(gate), connection_(connection) {}
    ConnectionGate& gate_;
    Connection& connection_;
  };
  using Serve = std::function<void(Request&)>;

  // listen_socket is bound and listening; the gate accepts on it (non-blocking) but does not close it.
  ConnectionGate(int listen_socket, GateOptions options, Serve serve);
  ~ConnectionGate();
  ConnectionGate(const ConnectionGate&) = delete;
  ConnectionGate& operator=(const ConnectionGate&) = delete;

  // Accepts and serves until stop(); then closes every waiting connection, ends the reading side of
  // those on threads (a body still coming is cut short; answers being made still go out), waits for
  // the threads and returns.
  void run();
  void stop();  // from any thread

 private:
  using Clock = std::chrono::steady_clock;
  enum class State { awaiting_head, ready, on_thread, lingering };

  void accept_all();
  void examine_head(Connection& c, std::uint32_t events);
  void drain(Connection& c);
  void expire(Clock::time_point now);
  int next_wait_ms(Clock::time_point now) const;
  bool make_room();
  Connection* next_eligible();
  void thread_loop();
  void finish(Connection& c);
  void await_head(Connection& c, std::chrono::milliseconds timeout);
  void to_ready(Connection& c);
  void refuse(Connection& c, int status, const std::string& message);
  void linger(Connection& c);
  void close_now(Connection& c);
  void watch(Connection& c);
  void unwatch(Connection& c);
  void say(const std::string& line) const;

  const int listen_socket_;
  const GateOptions options_;
  const Serve serve_;
  int epoll_ = -1;
  int wake_ = -1;  // eventfd: stop() rings it

  std::mutex mutex_;  // guards what follows, and every Connection's fields
  std::condition_variable work_;  // threads wait here for a ready request
  bool stopping_ = false;
  std::uint64_t next_id_ = 2;  // 0 and 1 tag the listening socket and the eventfd in epoll
  std::map<std::uint64_t, std::unique_ptr<Connection>> connections_;
  std::deque<std::uint64_t> ready_;  // heads complete, oldest first
  int body_threads_ = 0;  // threads still reading a body
  std::vector<std::thread> threads_;
};

}  // namespace hvi::server
