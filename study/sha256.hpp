// SHA-256 (FIPS 180-4), used for the case hash: a stable fingerprint of a case's resolved input.
// Incremental: update() any number of times, then finish() once.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace tkasim::study {

class Sha256 {
 public:
  using Digest = std::array<std::uint8_t, 32>;

  Sha256();
  void update(const void* data, std::size_t size);
  void update(std::string_view text) { update(text.data(), text.size()); }
  // Pads, processes the last block and returns the digest; the object must not be used after.
  Digest finish();

 private:
  void processBlock(const std::uint8_t* block);

  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

// Lower-case hex of a digest (64 characters).
std::string toHex(const Sha256::Digest& digest);
// Lower-case hex SHA-256 of a text.
std::string calcSha256Hex(std::string_view text);

}  // namespace tkasim::study
