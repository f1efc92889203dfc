#include <gtest/gtest.h>

#include <string>

#include "gransweep/sha256.hpp"

using gransweep::Sha256;
using gransweep::sha256_hex;

namespace {

std::string hex(const std::array<std::uint8_t, 32>& d) {
  static const char* const digits = "0123456789abcdef";
  std::string out;
  for (auto b : d) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

}  // namespace

// FIPS 180-4 / NIST CAVS examples.
TEST(Sha256, StandardVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmno"
                       "ijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu"),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Padding edge cases (55, 56, 63, 64 bytes) and incremental updates of odd sizes agree
// with one-shot hashing.
TEST(Sha256, IncrementalEqualsOneShot) {
  EXPECT_EQ(sha256_hex(std::string(55, 'x')).size(), 64u);
  for (std::size_t n : {0u, 1u, 55u, 56u, 57u, 63u, 64u, 65u, 127u, 128u, 1000u}) {
    std::string text;
    for (std::size_t i = 0; i < n; ++i) text += static_cast<char>('a' + i % 26);
    Sha256 sha;
    for (std::size_t i = 0; i < n;) {
      const std::size_t step = std::min<std::size_t>(1 + i % 7, n - i);
      sha.update(std::string_view(text).substr(i, step));
      i += step;
    }
    EXPECT_EQ(hex(sha.finish()), sha256_hex(text)) << n << " bytes";
  }
  // Known value across a block boundary: 64 'a's.
  EXPECT_EQ(sha256_hex(std::string(64, 'a')),
            "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}
