#pragma once
// Where a request's body ends (RFC 9112 §6), checked on its head before a byte of the body is read:
// so that no two readers of one request can disagree on it (which is how requests are smuggled past
// a proxy), and a length the server will refuse is refused at once rather than after the body.
#include <cstddef>
#include <string>
#include <vector>

namespace hvi::server {

struct FramingHeaders {
  std::vector<std::string> content_length;  // every Content-Length value, in order
  std::vector<std::string> transfer_encoding;
  std::vector<std::string> expect;
};

// Throws ApiError with the header as its field:
// - 400 Content-Length: two different values, or one that is not a decimal number;
// - 413 Content-Length: a negative length, or one over max_body_bytes;
// - 400 Transfer-Encoding: together with a Content-Length; 501: a coding other than chunked;
// - 417 Expect: an expectation other than 100-continue.
void check_framing(const FramingHeaders& headers, std::size_t max_body_bytes);

}  // namespace hvi::server
