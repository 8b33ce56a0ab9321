#pragma once
// A request the API refuses (SPEC §7: bad input gets a 4xx with a clear message). Thrown anywhere
// below the router and answered as {"error": what(), "field": field} with this status, so no
// handler builds an error body by hand.
#include <stdexcept>
#include <string>

namespace hvi::server {

struct ApiError : std::runtime_error {
  int status;
  std::string field;  // the offending field's dotted path, "body", a header or a path segment

  ApiError(int status_, std::string field_, const std::string& message)
      : std::runtime_error(message), status(status_), field(std::move(field_)) {}
};

}  // namespace hvi::server
