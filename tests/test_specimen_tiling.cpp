// tile_specimen: the quick specimen (1,750 spheres) tiled 2 x 2 in x and z is the same
// physical state four times over: the same overlaps particle by particle (from a
// neighbour search of its own, which would find any pair the tiling put too close), the
// same loads after a step (which needs every contact's history carried over, with A and B
// exchanged where the copy reverses them), and the same stresses after a short shear.
// renumbered: the tiled state on one Morton curve is again the same physical state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "gransweep/run_plan.hpp"
#include "gransweep/scene.hpp"
#include "gransweep/shear_run.hpp"
#include "gransweep/spatial_order.hpp"
#include "gransweep/specimen_tiling.hpp"
#include "gransweep/state_file.hpp"
#include "gransweep/system.hpp"
#include "scratch_dir.hpp"

namespace gransweep {
namespace {

constexpr TileCounts kTiles{2, 1, 2};

struct Fixture {
  Scene scene;
  SystemState original;
  SystemConfig config;
};

Fixture quick_specimen() {
  testing::ScratchDir dir("tiling");
  Fixture f{load_scene_file(GRANSWEEP_SOURCE_DIR "/sweeps/scenes/quick.json"), {}, {}};
  prepare_specimen_only(f.scene, dir.path().string());
  f.original = read_specimen((dir.path() / "specimen.h5").string()).state;
  const auto& r = f.original.particles.r;
  f.config = SystemConfig{shear_time_step(f.scene).dt,
                          f.scene.numerics.skin * *std::min_element(r.begin(), r.end()),
                          f.scene.numerics.max_overlap};
  return f;
}

// Per particle, its overlaps with every particle it touches, sorted, from a neighbour
// list built afresh (not from the stored contacts).
std::vector<std::vector<double>> overlaps(const SystemState& s, double skin) {
  NeighborList list(skin);
  list.rebuild(s.box, s.particles, &s.group);
  std::vector<std::vector<double>> out(s.particles.size());
  for (const Contact& c : list.contacts()) {
    const Vec3 d = s.box.min_image(s.particles.x[c.j] - s.particles.x[c.i]);
    const double delta = s.particles.r[c.i] + s.particles.r[c.j] - d.norm();
    if (delta <= 0) continue;
    out[c.i].push_back(delta);
    out[c.j].push_back(delta);
  }
  for (auto& v : out) std::sort(v.begin(), v.end());
  return out;
}

TEST(SpecimenTiling, SameOverlapsAndLoadsAsTheOriginal) {
  const Fixture f = quick_specimen();
  const SystemState tiled = tile_specimen(f.original, kTiles);
  const std::size_t n = f.original.particles.size(), tiles = 4;
  ASSERT_EQ(tiled.particles.size(), tiles * n);
  EXPECT_EQ(tiled.box.size[0], 2 * f.original.box.size[0]);
  EXPECT_EQ(tiled.box.size[1], f.original.box.size[1]);
  EXPECT_EQ(tiled.box.size[2], 2 * f.original.box.size[2]);
  EXPECT_EQ(tiled.contacts.size(), tiles * f.original.contacts.size());
  for (std::size_t q = 0; q < tiled.particles.size(); ++q)
    ASSERT_EQ(tiled.group[q], f.original.group[q % n]) << "particle " << q;

  // The same contacts, particle by particle, and no new ones: an overlap distribution
  // that differs anywhere (a copy shifted by a wrong length, a box not multiplied) fails.
  const auto before = overlaps(f.original, f.config.skin_length);
  const auto after = overlaps(tiled, f.config.skin_length);
  std::map<std::size_t, int> count_histogram;
  std::size_t touching = 0;
  // Shifted coordinates round differently: a few ulp of the box length, 1e-17 m here,
  // against overlaps of 1e-10 to 1e-5 m.
  const double round_off = 1e-14 * tiled.box.size.maxCoeff();
  for (std::size_t q = 0; q < after.size(); ++q) {
    const auto& want = before[q % n];
    ASSERT_EQ(after[q].size(), want.size()) << "particle " << q;
    for (std::size_t k = 0; k < want.size(); ++k)
      ASSERT_NEAR(after[q][k], want[k], 1e-9 * want[k] + round_off) << "particle " << q;
    ++count_histogram[want.size()];
    touching += want.size();
  }
  EXPECT_GT(touching, 4 * n);  // a consolidated packing, coordination above 2
  EXPECT_GT(count_histogram.size(), 3u);

  // One step from the stored histories: the same force and torque on every copy. A
  // history dropped, or carried across the exchange of A and B without its sign, fails.
  System one(f.original, f.scene.contact, f.config);
  System four(tiled, f.scene.contact, f.config);
  for (System* s : {&one, &four}) {
    s->set_group_velocity(Group::kTopPlaten, Vec3(f.scene.loading.shear_velocity, 0, 0));
    s->set_group_velocity(Group::kBottomPlaten, Vec3::Zero());
    s->step();
  }
  double f_scale = 0;
  for (const Vec3& force : one.particles().f) f_scale = std::max(f_scale, force.norm());
  double t_scale = 0;
  for (const Vec3& torque : one.particles().t) t_scale = std::max(t_scale, torque.norm());
  std::size_t exchanged = 0;
  for (const Contact& c : tiled.contacts) exchanged += c.i % n > c.j % n;
  EXPECT_GT(exchanged, 0u);  // the case the sign rule is for is exercised
  for (std::size_t q = 0; q < tiled.particles.size(); ++q) {
    ASSERT_LT((four.particles().f[q] - one.particles().f[q % n]).norm(), 1e-9 * f_scale)
        << "particle " << q;
    ASSERT_LT((four.particles().t[q] - one.particles().t[q % n]).norm(), 1e-9 * t_scale)
        << "particle " << q;
  }
}

// The tiled state renumbered along one Morton curve through the whole box (dem-bench
// --spatial-order): every array permuted, every contact on its particles' new numbers
// (with A and B exchanged where the numbers reverse them), in list order; one step then
// gives every particle the load it gets in the tile-major numbering.
TEST(SpecimenTiling, RenumberedAlongOneCurveIsTheSameState) {
  const Fixture f = quick_specimen();
  const SystemState tiled = tile_specimen(f.original, kTiles);
  const double r_max = *std::max_element(tiled.particles.r.begin(), tiled.particles.r.end());
  const std::vector<std::uint32_t> order = spatial_order(tiled.particles.x, 2 * r_max);
  const SystemState curve = renumbered(tiled, order);
  const std::size_t n = tiled.particles.size();
  ASSERT_EQ(curve.particles.size(), n);
  ASSERT_EQ(curve.contacts.size(), tiled.contacts.size());
  std::size_t moved = 0;
  for (std::size_t q = 0; q < n; ++q) {
    ASSERT_EQ(curve.particles.x[q], tiled.particles.x[order[q]]);
    ASSERT_EQ(curve.particles.inv_inertia[q], tiled.particles.inv_inertia[order[q]]);
    ASSERT_EQ(curve.group[q], tiled.group[order[q]]);
    ASSERT_EQ(curve.x_at_build[q], tiled.x_at_build[order[q]]);
    moved += order[q] != q;
  }
  EXPECT_GT(moved, n / 2);  // really another numbering
  EXPECT_TRUE(std::is_sorted(curve.contacts.begin(), curve.contacts.end(),
                             [](const Contact& a, const Contact& b) {
                               return std::pair(a.i, a.j) < std::pair(b.i, b.j);
                             }));
  EXPECT_THROW(renumbered(tiled, std::vector<std::uint32_t>(n, 0)), std::invalid_argument);

  System before(tiled, f.scene.contact, f.config);
  System after(curve, f.scene.contact, f.config);
  for (System* s : {&before, &after}) {
    s->set_group_velocity(Group::kTopPlaten, Vec3(f.scene.loading.shear_velocity, 0, 0));
    s->set_group_velocity(Group::kBottomPlaten, Vec3::Zero());
    s->step();
  }
  double f_scale = 0, t_scale = 0;
  for (const Vec3& force : before.particles().f) f_scale = std::max(f_scale, force.norm());
  for (const Vec3& torque : before.particles().t) t_scale = std::max(t_scale, torque.norm());
  for (std::size_t q = 0; q < n; ++q) {
    ASSERT_LT((after.particles().f[q] - before.particles().f[order[q]]).norm(), 1e-9 * f_scale)
        << "particle " << q;
    ASSERT_LT((after.particles().t[q] - before.particles().t[order[q]]).norm(), 1e-9 * t_scale)
        << "particle " << q;
  }
}

TEST(SpecimenTiling, ShortShearGivesTheOriginalsStresses) {
  const Fixture f = quick_specimen();
  System one(f.original, f.scene.contact, f.config);
  System four(tile_specimen(f.original, kTiles), f.scene.contact, f.config);
  // 300 steps at the shear velocity with the platen height held: the stresses the top
  // platen feels, per unit area, and the energy turned over, per tile.
  for (System* s : {&one, &four}) {
    s->restart_phase();
    s->set_group_velocity(Group::kTopPlaten, Vec3(f.scene.loading.shear_velocity, 0, 0));
    s->set_group_velocity(Group::kBottomPlaten, Vec3::Zero());
    s->run(300);
  }
  auto stress = [](const System& s) -> Vec3 {
    return s.group_force(Group::kTopPlaten) / (s.box().size[0] * s.box().size[2]);
  };
  const Vec3 want = stress(one), got = stress(four);
  ASSERT_GT(want[1], 0);
  // Copies differ only by round-off (shifted coordinates, the order forces are summed),
  // which 300 steps grow to about 1e-12 of sigma_n; a contact history dropped or signed
  // wrongly moves both stresses by about 1 %.
  EXPECT_NEAR(got[0], want[0], 1e-9 * std::abs(want[1]));
  EXPECT_NEAR(got[1], want[1], 1e-9 * std::abs(want[1]));
  EXPECT_NEAR(four.ledger().work_in, 4 * one.ledger().work_in,
              1e-9 * std::abs(one.ledger().work_in));
  EXPECT_EQ(four.touching_count(), 4 * one.touching_count());
}

}  // namespace
}  // namespace gransweep
