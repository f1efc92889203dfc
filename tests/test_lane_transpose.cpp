// The block transposes that move contact histories and particle motion in and out of
// SIMD lanes: every double lands in its own lane and field, and stores leave the
// records of unused lanes (and every byte past a record) untouched.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "gransweep/lane_transpose.hpp"

namespace gransweep {
namespace {

// kLanes records of `width` doubles, spread apart and out of order in one buffer, each
// followed by sentinels.
struct Records {
  explicit Records(int width) : buffer(kLanes * 16, -1.0) {
    for (int l = 0; l < kLanes; ++l) {
      rows[l] = buffer.data() + 16 * (kLanes - 1 - l) + 3;
      for (int f = 0; f < width; ++f) rows[l][f] = 100.0 * l + f;
    }
  }
  std::vector<double> buffer;
  std::array<double*, kLanes> rows{};
};

TEST(LaneTranspose, LoadsPutFieldFOfLaneLIntoLaneLOfFieldF) {
  Records four(4);
  std::array<DoubleLanes, 4> q;
  load_transposed4(four.rows.data(), q);
  Records two(2);
  std::array<DoubleLanes, 2> p;
  load_transposed2(two.rows.data(), p);
  for (int l = 0; l < kLanes; ++l) {
    for (int f = 0; f < 4; ++f) EXPECT_EQ(q[f][l], 100.0 * l + f) << "lane " << l << " field " << f;
    for (int f = 0; f < 2; ++f) EXPECT_EQ(p[f][l], 100.0 * l + f) << "lane " << l << " field " << f;
  }
}

TEST(LaneTranspose, StoresWriteOnlyTheUsedLanesRecords) {
  for (int used = 1; used <= kLanes; ++used) {
    Records four(4), two(2);
    std::array<DoubleLanes, 4> q;
    std::array<DoubleLanes, 2> p;
    for (int f = 0; f < 4; ++f) q[f] = DoubleLanes([&](auto l) { return -7.0 - 10.0 * l - f; });
    for (int f = 0; f < 2; ++f) p[f] = DoubleLanes([&](auto l) { return -7.0 - 10.0 * l - f; });
    const std::vector<double> before4 = four.buffer, before2 = two.buffer;
    store_transposed4(q, four.rows.data(), used);
    store_transposed2(p, two.rows.data(), used);
    for (int l = 0; l < kLanes; ++l) {
      for (int f = 0; f < 4; ++f)
        EXPECT_EQ(four.rows[l][f], l < used ? -7.0 - 10.0 * l - f : 100.0 * l + f);
      for (int f = 0; f < 2; ++f)
        EXPECT_EQ(two.rows[l][f], l < used ? -7.0 - 10.0 * l - f : 100.0 * l + f);
    }
    // Nothing outside the records changed.
    for (std::size_t k = 0; k < four.buffer.size(); ++k) {
      const bool in_record4 = [&] {
        for (int l = 0; l < kLanes; ++l)
          if (&four.buffer[k] >= four.rows[l] && &four.buffer[k] < four.rows[l] + 4) return true;
        return false;
      }();
      const bool in_record2 = [&] {
        for (int l = 0; l < kLanes; ++l)
          if (&two.buffer[k] >= two.rows[l] && &two.buffer[k] < two.rows[l] + 2) return true;
        return false;
      }();
      if (!in_record4) {
        EXPECT_EQ(four.buffer[k], before4[k]) << "used " << used << " at " << k;
      }
      if (!in_record2) {
        EXPECT_EQ(two.buffer[k], before2[k]) << "used " << used << " at " << k;
      }
    }
  }
}

}  // namespace
}  // namespace gransweep
