#pragma once
// The socket side of the API: connections through ConnectionGate (slow and idle clients hold no
// thread), each request read and answered by cpp-httplib on a RequestStream (deadlines on the body
// and the answer), and handed, whatever its method or path, to HttpApi. It owns what only the
// transport can enforce, before a byte of the body is read: the body's framing (message_framing.hpp;
// a length over the limit is 413 at once, also for Expect: 100-continue), the Host and Origin of the
// request (origin_policy.hpp: 403), the token and content type (HttpApi::refusal_before_body), and
// the body limit while reading (over 1 MiB: 413, read no further). A request whose body is not read
// in full, or that is refused, ends its connection; httplib's own refusals (400/404/414) get the
// API's JSON error.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "connection_gate.hpp"
#include "http_api.hpp"
#include "origin_policy.hpp"

namespace hvi::server {

struct ListenOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (bind() says which)
  std::size_t max_body_bytes = 1u << 20;  // 1 MiB
  int threads = 16;  // requests served at once
  int max_connections = 256;  // open connections (ConnectionGate)
  std::vector<std::string> allowed_origins;  // sites beyond the bound address (OriginPolicy)
  std::function<void(const std::string&)> access_log;  // one line per request; may be empty
};

class HttpServer {
 public:
  HttpServer(HttpApi& api, ListenOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds the address and returns the port; throws std::runtime_error when it cannot.
  int bind();
  // Serves until stop() (from any thread, a signal handler's thread included).
  void listen();
  void stop();

 private:
  class Listener;  // httplib::Server, driven one request at a time
  void install_handlers();
  void serve(ConnectionGate::Request& request);
  // What the transport refuses on the request's head alone (framing, Host and Origin, then the
  // API's token and content type); nullopt when nothing.
  template <typename Request>
  std::optional<ApiResponse> refusal_of_head(const Request& req);

  HttpApi& api_;
  ListenOptions options_;
  std::unique_ptr<Listener> server_;
  std::optional<OriginPolicy> origins_;  // once bound: it needs the port
  std::unique_ptr<ConnectionGate> gate_;
};

}  // namespace hvi::server
