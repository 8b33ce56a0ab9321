#include "http_server.hpp"

#include <httplib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "api_error.hpp"
#include "message_framing.hpp"
#include "request_stream.hpp"

namespace hvi::server {

// httplib's server without its accept loop and thread pool (connection_gate.hpp says why): the gate
// hands each request to serve(), which has httplib read it from a RequestStream, route it to the
// handlers below and write the answer.
class HttpServer::Listener : public httplib::Server {
 public:
  // httplib listens with a backlog of 5: a burst of clients connecting at once (50 submissions)
  // overflows it and the kernel drops or resets the excess. Listening again on the bound socket
  // widens the queue (Linux updates the backlog of a listening socket).
  void widen_backlog() { ::listen(svr_sock_, SOMAXCONN); }
  int socket() const { return svr_sock_; }
  void close_socket() {
    const int s = svr_sock_.exchange(INVALID_SOCKET);
    if (s != INVALID_SOCKET) ::close(s);
  }
  // One request: read, routed, answered; false when the connection failed on the way.
  bool serve_one(httplib::Stream& stream, bool last_request, bool& client_closes) {
    return process_request(stream, last_request, client_closes, nullptr);
  }
};

namespace {

using std::chrono::milliseconds;

// On a thread, a request is read (body included) within read_within and answered within
// write_within, each wait for the client at most io_timeout; before that the gate's limits hold.
constexpr milliseconds io_timeout{5000}, read_within{10000}, write_within{10000};
const GateOptions gate_defaults;

// One request on its thread, as the handlers see it (they run on that thread, inside serve()).
struct Exchange {
  ConnectionGate::Request& request;
  RequestStream& stream;
  bool last_request;  // the connection's last: httplib says Connection: close
  bool body_consumed = false;  // whatever body the request declared was read to its end
  bool keep = false;  // answered so that the connection takes the next request
};
thread_local Exchange* current = nullptr;

bool declares_body(const httplib::Request& req) {
  return req.has_header("Content-Length") || req.has_header("Transfer-Encoding");
}

ApiRequest to_api_request(const httplib::Request& req, std::string body) {
  ApiRequest r;
  r.method = req.method;
  r.path = req.path;
  for (const auto& [key, value] : req.params) r.query.emplace(key, value);
  r.body = std::move(body);
  r.has_body = declares_body(req);
  r.content_type = req.get_header_value("Content-Type");
  r.authorization = req.get_header_value("Authorization");
  r.submitter = req.remote_addr;
  return r;
}

FramingHeaders framing_of(const httplib::Request& req) {
  FramingHeaders framing;
  const auto values = [&](const char* name, std::vector<std::string>& out) {
    const auto [first, last] = req.headers.equal_range(name);
    for (auto it = first; it != last; ++it) out.push_back(it->second);
  };
  values("Content-Length", framing.content_length);
  values("Transfer-Encoding", framing.transfer_encoding);
  values("Expect", framing.expect);
  return framing;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void send(const ApiResponse& response, httplib::Response& res) {
  res.status = response.status;
  for (const auto& [name, value] : response.headers) res.set_header(name, value);
  if (!response.content_type.empty()) res.set_content(response.body, response.content_type.c_str());
}

// httplib's own refusals come without a body: give them the API's JSON error.
void fill_error_body(httplib::Response& res) {
  if (!res.body.empty()) return;
  std::string field, message;
  switch (res.status) {
    case 400:
      field = "request";
      message = "malformed HTTP request";
      break;
    case 404:
      field = "path";
      message = "no such resource";
      break;
    case 413:
      field = "body";
      message = "request body over the limit";
      break;
    case 414:
      field = "path";
      message = "request URI too long";
      break;
    case 416:
      field = "Range";
      message = "range not satisfiable";
      break;
    default: message = "request refused (HTTP " + std::to_string(res.status) + ")"; break;
  }
  send(error_response(res.status, field, message), res);
}

}  // namespace

HttpServer::HttpServer(HttpApi& api, ListenOptions options)
    : api_(api), options_(std::move(options)), server_(std::make_unique<Listener>()) {
  install_handlers();
}

HttpServer::~HttpServer() {
  stop();
  gate_.reset();
  server_->close_socket();
}

template <typename Request>
std::optional<ApiResponse> HttpServer::refusal_of_head(const Request& req) {
  try {
    check_framing(framing_of(req), options_.max_body_bytes);
    if (req.get_header_value_count("Host") > 1)
      throw ApiError(400, "Host", "two Host headers: a request names one service");
    origins_->check(req.get_header_value("Host"), req.has_header("Origin"), req.get_header_value("Origin"));
  } catch (const ApiError& e) {
    return error_response(e.status, e.field, e.what());
  }
  if (declares_body(req)) return api_.refusal_before_body(to_api_request(req, ""));
  return std::nullopt;
}

void HttpServer::install_handlers() {
  httplib::Server& s = *server_;
  const std::size_t limit = options_.max_body_bytes;
  s.set_payload_max_length(limit);  // a backstop: refusal_of_head refuses a declared length over it

  const auto plain = [this](const httplib::Request& req, httplib::Response& res) {
    send(api_.handle(to_api_request(req, req.body)), res);
  };
  // Methods that carry a body read it here, so a chunked body (no Content-Length) is held to the
  // limit too.
  const auto with_body = [this, limit](const httplib::Request& req, httplib::Response& res,
                                       const httplib::ContentReader& read) {
    std::string body;
    bool over_limit = false;
    const bool complete = read([&](const char* data, std::size_t length) {
      if (body.size() + length > limit) {
        over_limit = true;
        return false;
      }
      body.append(data, length);
      return true;
    });
    if (!complete) {
      // The rest of the body stays unread: the connection ends after the answer (post-routing).
      if (over_limit || res.status == 413)
        send(error_response(413, "body", "request body over the " + std::to_string(limit) + "-byte limit"), res);
      else if (current && current->stream.timed_out())
        send(error_response(408, "body",
                            "the request body did not arrive in time (" + std::to_string(io_timeout.count() / 1000) +
                                " s without a byte, or " + std::to_string(read_within.count() / 1000) + " s in all)"),
             res);
      else send(error_response(400, "body", "the request body could not be read"), res);
      return;
    }
    if (current) {
      current->body_consumed = true;
      current->request.body_read();
    }
    send(api_.handle(to_api_request(req, std::move(body))), res);
  };
  const std::string any = ".*";
  s.Get(any, plain);
  s.Options(any, plain);
  s.Post(any, httplib::Server::HandlerWithContentReader(with_body));
  s.Post(any, httplib::Server::Handler(plain));
  s.Put(any, httplib::Server::HandlerWithContentReader(with_body));
  s.Put(any, httplib::Server::Handler(plain));
  s.Patch(any, httplib::Server::HandlerWithContentReader(with_body));
  s.Patch(any, httplib::Server::Handler(plain));
  s.Delete(any, httplib::Server::HandlerWithContentReader(with_body));
  s.Delete(any, httplib::Server::Handler(plain));

  // "Expect: 100-continue" asks whether to send the body: refused here on the head alone (a length
  // over the limit, a foreign Origin, no token...), the client never sends it.
  s.set_expect_100_continue_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (const std::optional<ApiResponse> refused = refusal_of_head(req)) {
      send(*refused, res);
      return res.status;
    }
    return 100;
  });
  // Every request comes here first, once its head is read and before its body: what the head alone
  // is refused for is answered now. A request that declares no body (no Content-Length, not
  // chunked) has none (RFC 9112 §6.3) and is answered here too, where httplib would wait for the
  // client to hang up; so are methods httplib knows but routes nowhere (TRACE, CONNECT: 405).
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (const std::optional<ApiResponse> refused = refusal_of_head(req)) {
      send(*refused, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    static const char* const routed[] = {"GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS"};
    const bool routed_method = std::find(std::begin(routed), std::end(routed), req.method) != std::end(routed);
    const bool body = declares_body(req);
    if (routed_method && body) return httplib::Server::HandlerResponse::Unhandled;
    if (current) {
      current->body_consumed = !body;
      current->request.body_read();
    }
    send(api_.handle(to_api_request(req, "")), res);
    return httplib::Server::HandlerResponse::Handled;
  });
  // Just before the answer goes out: whether the connection takes another request. Only after a
  // success whose body was read to its end — after a refusal, bytes the client still sends (the
  // rest of a body) must never be taken for a request.
  s.set_post_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    Exchange* e = current;
    if (!e) return;
    e->keep = e->body_consumed && res.status < 400 && !e->last_request && req.version == "HTTP/1.1" &&
              lower(req.get_header_value("Connection")) != "close";
    res.headers.erase("Keep-Alive");
    res.headers.erase("Connection");
    if (e->keep)
      res.set_header("Keep-Alive", "timeout=" + std::to_string(gate_defaults.keep_alive_timeout.count() / 1000) +
                                       ", max=" + std::to_string(e->request.requests_left()));
    else res.set_header("Connection", "close");
    e->stream.start_answer(write_within);
  });
  s.set_error_handler([](const httplib::Request&, httplib::Response& res) { fill_error_body(res); });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    send(error_response(500, "", "internal error"), res);
  });
  if (options_.access_log)
    s.set_logger([log = options_.access_log](const httplib::Request& req, const httplib::Response& res) {
      log(req.remote_addr + " " + req.method + " " + req.path + " " + std::to_string(res.status));
    });
}

void HttpServer::serve(ConnectionGate::Request& request) {
  RequestStream stream(request.socket(), io_timeout, read_within);
  Exchange exchange{request, stream, !request.may_keep_alive()};
  current = &exchange;
  bool client_closes = false;
  const bool answered = server_->serve_one(stream, exchange.last_request, client_closes);
  current = nullptr;
  if (answered && exchange.keep && !client_closes && !stream.timed_out()) request.keep_alive();
}

int HttpServer::bind() {
  const int port = options_.port == 0 ? server_->bind_to_any_port(options_.host)
                                      : (server_->bind_to_port(options_.host, options_.port) ? options_.port : -1);
  if (port < 0)
    throw std::runtime_error("cannot listen on " + options_.host + ":" + std::to_string(options_.port) +
                             " (address in use or not this machine's)");
  server_->widen_backlog();
  origins_.emplace(options_.host, port, options_.allowed_origins);
  GateOptions gate = gate_defaults;
  gate.threads = options_.threads;
  gate.bodyless_reserve = std::max(1, options_.threads / 4);
  gate.max_connections = options_.max_connections;
  gate.log = options_.access_log;
  gate_ = std::make_unique<ConnectionGate>(server_->socket(), gate,
                                           [this](ConnectionGate::Request& request) { serve(request); });
  return port;
}

void HttpServer::listen() {
  if (!gate_) throw std::logic_error("HttpServer::listen before bind");
  gate_->run();
  server_->close_socket();  // refuse new connections at once rather than leave them in the backlog
}

void HttpServer::stop() {
  if (gate_) gate_->stop();
}

}  // namespace hvi::server
