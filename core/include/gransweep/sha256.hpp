// SHA-256 (FIPS 180-4), for job and spec identities and the checksums of a run's output
// files. Small and dependency-free.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace gransweep {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view data);
  // The digest; the object must not be updated afterwards.
  std::array<std::uint8_t, 32> finish();

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes so far
};

// Lower-case hex of a digest (64 characters).
std::string hex_digest(const std::array<std::uint8_t, 32>& digest);

// Lower-case hex digest of data (64 characters).
std::string sha256_hex(std::string_view data);

}  // namespace gransweep
