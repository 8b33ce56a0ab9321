#pragma once
// SHA-256 (FIPS 180-4), self-contained: the run store keys runs by the digest of their resolved
// input, and no Debian crypto library is a dependency of this project.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace hvi {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  std::array<std::uint8_t, 32> digest();  // finishes the hash; the object must not be updated after

 private:
  void compress(const std::uint8_t* block);  // one 64-byte block, FIPS 180-4 §6.2.2

  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_bytes_ = 0;
};

// Lowercase hexadecimal SHA-256 of bytes (64 characters).
std::string sha256_hex(std::string_view bytes);

}  // namespace hvi
