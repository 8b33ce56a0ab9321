#include "request_stream.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>

namespace hvi::server {
namespace {

void address_of(const sockaddr_storage& address, std::string& ip, int& port) {
  char text[INET6_ADDRSTRLEN] = "";
  if (address.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(address);
    ::inet_ntop(AF_INET, &v4.sin_addr, text, sizeof text);
    port = ntohs(v4.sin_port);
  } else if (address.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(address);
    ::inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof text);
    port = ntohs(v6.sin6_port);
  }
  ip = text;
}

}  // namespace

RequestStream::RequestStream(int socket, std::chrono::milliseconds io_timeout, std::chrono::milliseconds read_within)
    : socket_(socket), io_timeout_(io_timeout), deadline_(Clock::now() + read_within) {}

void RequestStream::start_answer(std::chrono::milliseconds write_within) { deadline_ = Clock::now() + write_within; }

bool RequestStream::wait_for(short events) const {
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline_ - Clock::now());
  if (left.count() <= 0) {
    timed_out_ = true;
    return false;
  }
  pollfd p{socket_, events, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(std::min(left, io_timeout_).count()));
  if (ready == 0) timed_out_ = true;
  return ready > 0;  // POLLHUP and POLLERR too: the read or write that follows says what happened
}

bool RequestStream::is_readable() const { return wait_for(POLLIN); }
bool RequestStream::is_writable() const { return wait_for(POLLOUT); }

ssize_t RequestStream::read(char* ptr, size_t size) {
  while (true) {
    const ssize_t n = ::recv(socket_, ptr, size, MSG_DONTWAIT);
    if (n >= 0) return n;
    if (errno == EINTR) continue;
    if ((errno != EAGAIN && errno != EWOULDBLOCK) || !wait_for(POLLIN)) return -1;
  }
}

ssize_t RequestStream::write(const char* ptr, size_t size) {
  while (true) {
    const ssize_t n = ::send(socket_, ptr, size, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n >= 0) return n;
    if (errno == EINTR) continue;
    if ((errno != EAGAIN && errno != EWOULDBLOCK) || !wait_for(POLLOUT)) return -1;
  }
}

void RequestStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (::getpeername(socket_, reinterpret_cast<sockaddr*>(&address), &length) == 0) address_of(address, ip, port);
}

void RequestStream::get_local_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (::getsockname(socket_, reinterpret_cast<sockaddr*>(&address), &length) == 0) address_of(address, ip, port);
}

}  // namespace hvi::server
