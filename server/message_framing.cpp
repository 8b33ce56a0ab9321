#include "message_framing.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "api_error.hpp"

namespace hvi::server {
namespace {

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The elements of header values that may be comma-separated lists (RFC 9110 §5.3), trimmed.
std::vector<std::string> list_elements(const std::vector<std::string>& values) {
  std::vector<std::string> out;
  for (const std::string& value : values) {
    std::string_view rest = value;
    while (true) {
      const std::size_t comma = rest.find(',');
      out.emplace_back(trimmed(rest.substr(0, comma)));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string quoted(const std::string& text) {
  constexpr std::size_t limit = 40;
  return "'" + (text.size() > limit ? text.substr(0, limit) + "..." : text) + "'";
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

void check_content_length(const std::vector<std::string>& values, std::size_t max_body_bytes) {
  if (values.empty()) return;
  const std::vector<std::string> lengths = list_elements(values);
  for (const std::string& length : lengths)
    if (length != lengths.front())
      throw ApiError(400, "Content-Length",
                     "two different Content-Length values (" + quoted(lengths.front()) + " and " + quoted(length) +
                         "): the body's length is ambiguous");
  const std::string& length = lengths.front();
  if (length.size() > 1 && length.front() == '-' && all_digits(std::string_view(length).substr(1)))
    throw ApiError(413, "Content-Length", "a negative Content-Length (" + quoted(length) + ")");
  if (!all_digits(length))
    throw ApiError(400, "Content-Length", "Content-Length " + quoted(length) + " is not a number of bytes");
  const std::string limit = std::to_string(max_body_bytes);
  const std::string_view digits =
      std::string_view(length).substr(std::min(length.find_first_not_of('0'), length.size()));
  // Compared as text, so that no length is too long to compare.
  if (digits.size() > limit.size() || (digits.size() == limit.size() && digits > limit))
    throw ApiError(413, "Content-Length",
                   "the request body would be " + quoted(length) + " bytes, over the " + limit + "-byte limit");
}

}  // namespace

void check_framing(const FramingHeaders& headers, std::size_t max_body_bytes) {
  check_content_length(headers.content_length, max_body_bytes);
  if (!headers.transfer_encoding.empty()) {
    if (!headers.content_length.empty())
      throw ApiError(400, "Transfer-Encoding",
                     "both Transfer-Encoding and Content-Length: the body's length is ambiguous (send one)");
    const std::vector<std::string> codings = list_elements(headers.transfer_encoding);
    if (codings.size() != 1 || lower(codings.front()) != "chunked")
      throw ApiError(
          501, "Transfer-Encoding",
          "only 'Transfer-Encoding: chunked' is understood (got " + quoted(headers.transfer_encoding.front()) + ")");
  }
  for (const std::string& expectation : list_elements(headers.expect))
    if (lower(expectation) != "100-continue")
      throw ApiError(417, "Expect", "the only expectation met is 100-continue (got " + quoted(expectation) + ")");
}

}  // namespace hvi::server
