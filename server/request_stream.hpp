#pragma once
// httplib's Stream over one connected socket, for one request at a time (connection_gate.hpp hands
// the socket over). Unlike httplib's own SocketStream it reads no byte past what httplib asks for,
// so a kept-alive connection holds exactly the next request when this one is done, and it keeps two
// deadlines besides the wait for each read or write: the whole request must be read by one, the whole
// answer written by the other, so a client that trickles its body or reads its answer a byte at a
// time holds the thread no longer. It uses poll(), so no descriptor number is too high for it.
#include <httplib.h>

#include <chrono>
#include <string>

namespace hvi::server {

class RequestStream : public httplib::Stream {
 public:
  using Clock = std::chrono::steady_clock;

  // io_timeout bounds each wait for the client; read_within, from now, the whole request.
  RequestStream(int socket, std::chrono::milliseconds io_timeout, std::chrono::milliseconds read_within);

  // The answer goes out now: it must be written within this, from now.
  void start_answer(std::chrono::milliseconds write_within);
  // A wait for the client ended without it: io_timeout without a byte, or the deadline passed.
  bool timed_out() const { return timed_out_; }

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  int socket() const override { return socket_; }

 private:
  // Waits until the socket is ready for `events` (POLLIN / POLLOUT), for at most the io timeout and
  // never past the deadline; false when it is not.
  bool wait_for(short events) const;

  int socket_;
  std::chrono::milliseconds io_timeout_;
  Clock::time_point deadline_;
  mutable bool timed_out_ = false;
};

}  // namespace hvi::server
