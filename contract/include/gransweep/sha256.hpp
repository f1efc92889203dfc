// SHA-256, for job and spec identities and the checksums of a run's output files: OpenSSL's
// libcrypto (EVP), the kept implementation, behind the small interface the code uses.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX, kept out of the public headers

namespace gransweep {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;
  void update(std::string_view data);
  // The digest; the object must not be updated afterwards.
  std::array<std::uint8_t, 32> finish();

 private:
  struct Free {
    void operator()(evp_md_ctx_st* ctx) const;
  };
  std::unique_ptr<evp_md_ctx_st, Free> ctx_;
};

// Lower-case hex of a digest (64 characters).
std::string hex_digest(const std::array<std::uint8_t, 32>& digest);

// Lower-case hex digest of data (64 characters).
std::string sha256_hex(std::string_view data);

}  // namespace gransweep
