#pragma once
// Which sites may talk to the service (issue 14, item 3). A web page the user has open can make the
// browser send requests to the user's loopback service; two headers the page cannot forge say where
// a request really comes from and which name it was sent to:
// - Host must be an address of this service: the bound host and port (for a loopback bind also
//   127.0.0.1, localhost and [::1] on that port; for a wildcard bind any IP literal on that port),
//   or the host of an allowed origin. A page on another name that resolves here (DNS rebinding)
//   is refused, reads included.
// - Origin, when a browser sends one, must be this service's own (http:// and a Host above) or an
//   allowed origin given with --allowed-origin (the public URL behind a reverse proxy).
// Anything else is 403; a request without Host, 400.
#include <set>
#include <string>
#include <vector>

namespace hvi::server {

class OriginPolicy {
 public:
  // allowed_origins: "scheme://host[:port]" each (see normalise_origin).
  OriginPolicy(const std::string& bound_host, int port, const std::vector<std::string>& allowed_origins);

  // Throws ApiError: 400 (field Host) without a Host, 403 (field Host or Origin) for one not listed.
  void check(const std::string& host, bool has_origin, const std::string& origin) const;

  // "HTTPS://Example.org/" -> "https://example.org"; throws ConfigError (field --allowed-origin)
  // unless it is http or https, a host and at most a port.
  static std::string normalise_origin(const std::string& origin);

 private:
  bool own_host(const std::string& host) const;  // lower case, as a Host header carries it
  std::string listed(const std::string& scheme) const;  // for the messages: "" for hosts, "http://" for origins

  int port_;
  bool any_ip_literal_ = false;  // bound to 0.0.0.0 or ::
  std::set<std::string> own_hosts_;  // the bound address's Host values, lower case
  std::set<std::string> proxy_hosts_;  // the allowed origins' Host values
  std::set<std::string> origins_;  // the allowed origins (own ones are "http://" + an own host)
};

}  // namespace hvi::server
