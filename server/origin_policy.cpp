#include "origin_policy.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <utility>

#include "api_error.hpp"
#include "config_error.hpp"

namespace hvi::server {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trimmed(const std::string& s) {
  const std::size_t first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string quoted(const std::string& text) {
  constexpr std::size_t limit = 80;
  return "'" + (text.size() > limit ? text.substr(0, limit) + "..." : text) + "'";
}

// "host:port" -> {"host", "port"}; "[::1]:80" -> {"[::1]", "80"}; "host" -> {"host", ""}.
std::pair<std::string, std::string> split_authority(const std::string& authority) {
  const std::size_t colon = authority.rfind(':');
  const std::size_t bracket = authority.rfind(']');
  if (colon == std::string::npos || (bracket != std::string::npos && colon < bracket)) return {authority, ""};
  return {authority.substr(0, colon), authority.substr(colon + 1)};
}

bool valid_port(const std::string& port) {
  if (port.empty() || port.size() > 5 || !std::all_of(port.begin(), port.end(), ::isdigit)) return false;
  const int n = std::stoi(port);
  return n >= 1 && n <= 65535;
}

// An address no DNS answer can stand for: 192.0.2.7 or [2001:db8::7].
bool ip_literal(const std::string& host) {
  unsigned char address[16];
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    return ::inet_pton(AF_INET6, host.substr(1, host.size() - 2).c_str(), address) == 1;
  return ::inet_pton(AF_INET, host.c_str(), address) == 1;
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host == "[::1]" || host.rfind("127.", 0) == 0;
}

}  // namespace

std::string OriginPolicy::normalise_origin(const std::string& origin) {
  const auto bad = [&] {
    return ConfigError("--allowed-origin",
                       "must be http://HOST[:PORT] or https://HOST[:PORT], as a browser's address bar shows the "
                       "service's site (got " +
                           quoted(origin) + ")");
  };
  std::string o = lower(trimmed(origin));
  if (!o.empty() && o.back() == '/') o.pop_back();
  const std::size_t scheme_end = o.find("://");
  if (scheme_end == std::string::npos) throw bad();
  const std::string scheme = o.substr(0, scheme_end), authority = o.substr(scheme_end + 3);
  if ((scheme != "http" && scheme != "https") || authority.empty() ||
      authority.find_first_of("/?#@ \t") != std::string::npos)
    throw bad();
  const auto [host, port] = split_authority(authority);
  const bool has_port = host.size() < authority.size();
  if (host.empty() || (host.find(':') != std::string::npos && !(host.front() == '[' && host.back() == ']')) ||
      (has_port && !valid_port(port)))
    throw bad();
  // A browser leaves the scheme's own port out of Origin.
  if (port == (scheme == "https" ? "443" : "80")) return scheme + "://" + host;
  return o;
}

OriginPolicy::OriginPolicy(const std::string& bound_host, int port, const std::vector<std::string>& allowed_origins)
    : port_(port) {
  std::string suffix = std::to_string(port);
  suffix.insert(suffix.begin(), ':');  // (not ":" + ...: GCC 12 warns of a memcpy overlap there)
  const auto own = [&](const std::string& host) {
    own_hosts_.insert(host + suffix);
    if (port == 80) own_hosts_.insert(host);  // a browser leaves port 80 out of Host
  };
  const std::string host = lower(bound_host);
  if (is_loopback(host)) {
    for (const char* name : {"127.0.0.1", "localhost", "[::1]"}) own(name);
    if (host.rfind("127.", 0) == 0) own(host);
  } else if (host == "0.0.0.0" || host == "::" || host == "[::]") {
    any_ip_literal_ = true;
    own("localhost");
  } else {
    std::string name = host;
    if (name.find(':') != std::string::npos && name.front() != '[') {  // IPv6: bracketed in Host
      name.insert(0, 1, '[');
      name.push_back(']');
    }
    own(name);
  }
  for (const std::string& given : allowed_origins) {
    const std::string origin = normalise_origin(given);
    origins_.insert(origin);
    // Behind a reverse proxy the request keeps the public name as its Host (docs/http-api.md).
    const std::size_t scheme_end = origin.find("://");
    const std::string authority = origin.substr(scheme_end + 3);
    const auto [name, explicit_port] = split_authority(authority);
    proxy_hosts_.insert(authority);
    if (explicit_port.empty())
      proxy_hosts_.insert(authority + (origin.compare(0, scheme_end, "https") == 0 ? ":443" : ":80"));
  }
}

bool OriginPolicy::own_host(const std::string& host) const {
  if (own_hosts_.count(host)) return true;
  if (!any_ip_literal_) return false;
  const auto [name, port] = split_authority(host);
  return ip_literal(name) && (port == std::to_string(port_) || (port.empty() && port_ == 80));
}

std::string OriginPolicy::listed(const std::string& scheme) const {
  std::string out;
  for (const std::string& h : own_hosts_) out += (out.empty() ? "" : ", ") + scheme + h;
  if (any_ip_literal_) out += ", " + scheme + "<any IP address>:" + std::to_string(port_);
  for (const std::string& o : scheme.empty() ? proxy_hosts_ : origins_) out += ", " + o;
  return out;
}

void OriginPolicy::check(const std::string& host, bool has_origin, const std::string& origin) const {
  const std::string h = lower(trimmed(host));
  if (h.empty()) throw ApiError(400, "Host", "a request needs a Host header naming this service");
  if (!own_host(h) && !proxy_hosts_.count(h))
    throw ApiError(403, "Host",
                   "Host " + quoted(host) + " is not this service (it answers to " + listed("") +
                       "); a name it is reached by is allowed with hvi serve --allowed-origin");
  if (!has_origin) return;
  const std::string o = lower(trimmed(origin));
  if (origins_.count(o) || (o.rfind("http://", 0) == 0 && own_host(o.substr(7)))) return;
  throw ApiError(403, "Origin",
                 "cross-site request refused: Origin " + quoted(origin) + " is not this service's site (" +
                     listed("http://") + ")");
}

}  // namespace hvi::server
