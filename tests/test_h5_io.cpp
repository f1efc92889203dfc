// HDF5 files: checkpoints and specimens round-trip bit for bit, damaged files fail with
// the path in the message, and series and snapshots are readable by h5dump (and the
// snapshot's XDMF sidecar points at its .h5 by name).
#include <H5Cpp.h>  // to damage files the way a crash or another program would
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "gransweep/series_file.hpp"
#include "gransweep/snapshot_file.hpp"
#include "gransweep/state_file.hpp"

namespace gransweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kTiny = std::numeric_limits<double>::denorm_min();  // subnormal
constexpr double kMax = std::numeric_limits<double>::max();

// A fresh directory per test, removed afterwards.
class H5IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("gransweep_h5_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Every field distinct, with negative, signed-zero, subnormal and extreme values.
SystemState make_state(int n_particles = 4, bool with_contacts = true) {
  SystemState s;
  s.box.size = {1.1e-3, 2.0 / 3.0, -0.0 + 3.5e-3};
  s.box.periodic = {true, false, true};
  Particles& p = s.particles;
  for (int i = 0; i < n_particles; ++i) {
    const double a = 0.1 * (i + 1) + 1.0 / 3.0;
    p.x.push_back({a, -a / 7.0, a * 1e-5});
    p.v.push_back({-a, kTiny * (i + 1), 1.0 / (a + 11)});
    p.w.push_back({200.0 / a, -0.0, -a * a});
    p.f.push_back({1e-300 * a, -kMax / (i + 2), a / 13});
    p.t.push_back({-1e-310 * (i + 1), a / 17, -a / 19});
    p.r.push_back(1e-4 * a);
    p.m.push_back(2650 * a * 1e-12);
    p.inv_m.push_back(1.0 / p.m.back());
    p.inertia.push_back(0.4 * p.m.back() * p.r.back() * p.r.back());
    p.inv_inertia.push_back(1.0 / p.inertia.back());
    s.group.push_back(static_cast<std::uint8_t>(i % 3));
    s.x_at_build.push_back({a - 1e-9, -a / 7.0 + 1e-12, kTiny});
  }
  if (with_contacts) {
    for (int k = 0; k < 2; ++k) {
      Contact c{k, k + 2, {}};
      const double b = -0.3 * (k + 1) - 1.0 / 7.0;
      c.state.ft = {b, -b * 1e-3, kTiny * (k + 3)};
      c.state.mr = {-1e-308 * (k + 1), b / 3, -0.0};
      c.state.fdt = {b * b, 1.0 / b, 1e-200};
      c.state.mtw = -b * 1e-9;
      c.state.delta_max = 1e-6 * (k + 1) + 1e-22;
      c.state.delta_prev = -1e-7 / (k + 1);
      c.state.fn_prev = b * 12000;
      c.state.fdn_prev = -kTiny;
      c.state.touching = k == 0;
      s.contacts.push_back(c);
    }
  }
  s.neighbor_builds = 123456789012345ULL;
  s.step = (1ULL << 63) + 5;
  EnergyLedger& l = s.ledger;
  l.work_in = 0.1 + 0.2;
  l.kinetic_initial = 1.0 / 3.0;
  l.kinetic_translational = -0.0;
  l.kinetic_rotational = kTiny;
  l.stored_initial = {1e-5, 2e-5, 3e-5, 4e-5};
  l.stored = {-1.5e-9, 2.5e-9, kTiny, -kMax};
  l.contact_work = {7.0 / 3, 11.0 / 3, 13.0 / 3, 17.0 / 3};
  l.damped_normal = 1e-300;
  l.damped_tangential = -2e-300;
  l.normal_loading_work = 9.0 / 7.0;
  l.tangential_limit_work = -5.0 / 11.0;
  l.max_abs_residual = 5e-17;
  l.max_scale = 1.25;
  return s;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

template <class T>
void expect_bytes_equal(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  if (!a.empty()) {
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(T)), 0) << what;
  }
}

void expect_bits(const Vec3& a, const Vec3& b, const char* what) {
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(a[k], b[k])) << what << "[" << k << "]";
}

void expect_modes(const ModeEnergies& a, const ModeEnergies& b, const char* what) {
  EXPECT_TRUE(same_bits(a.normal, b.normal)) << what;
  EXPECT_TRUE(same_bits(a.tangential, b.tangential)) << what;
  EXPECT_TRUE(same_bits(a.rolling, b.rolling)) << what;
  EXPECT_TRUE(same_bits(a.twisting, b.twisting)) << what;
}

void expect_same_state(const SystemState& a, const SystemState& b) {
  expect_bits(a.box.size, b.box.size, "box.size");
  EXPECT_EQ(a.box.periodic, b.box.periodic);
  // Vec3 is three packed doubles, so the vectors compare as raw bytes.
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  expect_bytes_equal(a.particles.x, b.particles.x, "x");
  expect_bytes_equal(a.particles.v, b.particles.v, "v");
  expect_bytes_equal(a.particles.w, b.particles.w, "w");
  expect_bytes_equal(a.particles.f, b.particles.f, "f");
  expect_bytes_equal(a.particles.t, b.particles.t, "t");
  expect_bytes_equal(a.particles.r, b.particles.r, "r");
  expect_bytes_equal(a.particles.m, b.particles.m, "m");
  expect_bytes_equal(a.particles.inv_m, b.particles.inv_m, "inv_m");
  expect_bytes_equal(a.particles.inertia, b.particles.inertia, "inertia");
  expect_bytes_equal(a.particles.inv_inertia, b.particles.inv_inertia, "inv_inertia");
  expect_bytes_equal(a.group, b.group, "group");
  expect_bytes_equal(a.x_at_build, b.x_at_build, "x_at_build");
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const Contact &ca = a.contacts[k], &cb = b.contacts[k];
    EXPECT_EQ(ca.i, cb.i);
    EXPECT_EQ(ca.j, cb.j);
    expect_bits(ca.state.ft, cb.state.ft, "ft");
    expect_bits(ca.state.mr, cb.state.mr, "mr");
    expect_bits(ca.state.fdt, cb.state.fdt, "fdt");
    EXPECT_TRUE(same_bits(ca.state.mtw, cb.state.mtw));
    EXPECT_TRUE(same_bits(ca.state.delta_max, cb.state.delta_max));
    EXPECT_TRUE(same_bits(ca.state.delta_prev, cb.state.delta_prev));
    EXPECT_TRUE(same_bits(ca.state.fn_prev, cb.state.fn_prev));
    EXPECT_TRUE(same_bits(ca.state.fdn_prev, cb.state.fdn_prev));
    EXPECT_EQ(ca.state.touching, cb.state.touching);
  }
  EXPECT_EQ(a.neighbor_builds, b.neighbor_builds);
  EXPECT_EQ(a.step, b.step);
  const EnergyLedger &la = a.ledger, &lb = b.ledger;
  EXPECT_TRUE(same_bits(la.work_in, lb.work_in));
  EXPECT_TRUE(same_bits(la.kinetic_initial, lb.kinetic_initial));
  EXPECT_TRUE(same_bits(la.kinetic_translational, lb.kinetic_translational));
  EXPECT_TRUE(same_bits(la.kinetic_rotational, lb.kinetic_rotational));
  expect_modes(la.stored_initial, lb.stored_initial, "stored_initial");
  expect_modes(la.stored, lb.stored, "stored");
  expect_modes(la.contact_work, lb.contact_work, "contact_work");
  EXPECT_TRUE(same_bits(la.damped_normal, lb.damped_normal));
  EXPECT_TRUE(same_bits(la.damped_tangential, lb.damped_tangential));
  EXPECT_TRUE(same_bits(la.normal_loading_work, lb.normal_loading_work));
  EXPECT_TRUE(same_bits(la.tangential_limit_work, lb.tangential_limit_work));
  EXPECT_TRUE(same_bits(la.max_abs_residual, lb.max_abs_residual));
  EXPECT_TRUE(same_bits(la.max_scale, lb.max_scale));
}

// Runs a shell command, returning its exit code and its output.
std::pair<int, std::string> run(const std::string& command, const std::string& out_file) {
  const int status = std::system((command + " > '" + out_file + "' 2>&1").c_str());
  std::ifstream in(out_file);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST_F(H5IoTest, CheckpointRoundTripsBitExactly) {
  const SystemState s = make_state();
  const json meta = {{"sum", 0.1 + 0.2},
                     {"tiny", kTiny},
                     {"neg_zero", -0.0},
                     {"counter", std::uint64_t{18446744073709551615ULL}},
                     {"platen", {{"y", -1.0 / 3.0}, {"v", {1e-300, kMax}}}},
                     {"mode", "shear"}};
  const std::map<std::string, std::vector<double>> arrays = {
      {"strain", {0.0, 0.005, 1.0 / 3.0}}, {"tau", {-kTiny, 7e5, -0.0}}, {"empty", {}}};
  const std::string file = path("run.ckpt.h5");
  write_checkpoint(file, s, meta, arrays);
  EXPECT_FALSE(fs::exists(file + ".tmp"));

  const Checkpoint c = read_checkpoint(file);
  expect_same_state(s, c.state);
  EXPECT_EQ(c.meta, meta);
  EXPECT_TRUE(same_bits(c.meta["sum"].get<double>(), 0.1 + 0.2));
  EXPECT_TRUE(same_bits(c.meta["tiny"].get<double>(), kTiny));
  EXPECT_TRUE(same_bits(c.meta["neg_zero"].get<double>(), -0.0));
  EXPECT_TRUE(same_bits(c.meta["platen"]["y"].get<double>(), -1.0 / 3.0));
  EXPECT_EQ(c.meta["counter"].get<std::uint64_t>(), 18446744073709551615ULL);
  ASSERT_EQ(c.arrays.size(), arrays.size());
  for (const auto& [name, values] : arrays) expect_bytes_equal(values, c.arrays.at(name), "array");
}

TEST_F(H5IoTest, ZeroContactsAndZeroParticlesRoundTrip) {
  for (const int n : {3, 0}) {
    const SystemState s = make_state(n, false);
    const std::string file = path("empty" + std::to_string(n) + ".h5");
    write_checkpoint(file, s, json::object(), {});
    const Checkpoint c = read_checkpoint(file);
    EXPECT_TRUE(c.state.contacts.empty());
    expect_same_state(s, c.state);
    EXPECT_TRUE(c.arrays.empty());
    EXPECT_EQ(c.meta, json::object());
  }
}

TEST_F(H5IoTest, SpecimenRoundTripsAndIsNotACheckpoint) {
  const SystemState s = make_state();
  const json meta = {{"solid_fraction", 0.6123456789012345}, {"seed", 7}};
  const std::string file = path("specimen.h5");
  write_specimen(file, s, meta);
  const Specimen sp = read_specimen(file);
  expect_same_state(s, sp.state);
  EXPECT_EQ(sp.meta, meta);
  EXPECT_THROW(read_checkpoint(file), std::runtime_error);
}

TEST_F(H5IoTest, NonFiniteMetaIsRefusedBeforeWriting) {
  const std::string file = path("nan.h5");
  const json meta = {{"bad", std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_THROW(write_checkpoint(file, make_state(), meta, {}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file + ".tmp"));
}

TEST_F(H5IoTest, TruncatedOrMissingCheckpointThrowsNamingThePath) {
  const std::string file = path("cut.h5");
  write_checkpoint(file, make_state(40), {{"k", 1}}, {{"a", std::vector<double>(1000, 1.5)}});
  fs::resize_file(file, fs::file_size(file) / 2);
  try {
    read_checkpoint(file);
    FAIL() << "a truncated checkpoint was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
  const std::string missing = path("missing.h5");
  try {
    read_checkpoint(missing);
    FAIL() << "a missing checkpoint was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST_F(H5IoTest, InconsistentSizesThrowNamingTheDataset) {
  const std::string file = path("bad.h5");
  write_checkpoint(file, make_state(), json::object(), {});
  {  // Replace r by one of the wrong length.
    H5::H5File f(file, H5F_ACC_RDWR);
    H5::Group pg = f.openGroup("/system/particles");
    pg.unlink("r");
    const hsize_t n = 2;
    const double r[2] = {1, 2};
    pg.createDataSet("r", H5::PredType::IEEE_F64LE, H5::DataSpace(1, &n))
        .write(r, H5::PredType::NATIVE_DOUBLE);
  }
  try {
    read_checkpoint(file);
    FAIL() << "inconsistent sizes were accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find("/system/particles/r"), std::string::npos) << what;
  }
}

TEST_F(H5IoTest, SeriesIsReadableByH5dump) {
  const std::vector<SeriesColumn> columns = {{"strain", "1", "shear strain", {0.0, 0.005, 0.01}},
                                             {"tau", "Pa", "shear stress", {1e5, 2e5, 3e5}},
                                             {"mu_eff", "1", "tau / sigma_n", {0.1, 0.2, 0.3}}};
  const json attrs = {{"scene", "shear.json"}, {"normal_stress", 7e5}, {"steps", 1200}};
  const std::string file = path("series.h5");
  write_series(file, columns, attrs);
  EXPECT_FALSE(fs::exists(file + ".tmp"));
  const auto [code, out] = run("h5dump -H '" + file + "'", path("dump.txt"));
  EXPECT_EQ(code, 0) << out;
  for (const auto& c : columns) {
    EXPECT_NE(out.find("DATASET \"" + c.name + "\""), std::string::npos) << out;
  }
  EXPECT_NE(out.find("ATTRIBUTE \"units\""), std::string::npos) << out;
  EXPECT_NE(out.find("ATTRIBUTE \"normal_stress\""), std::string::npos) << out;

  std::vector<SeriesColumn> ragged = columns;
  ragged[1].values.pop_back();
  EXPECT_THROW(write_series(path("ragged.h5"), ragged, attrs), std::invalid_argument);
}

TEST_F(H5IoTest, SeriesReadsBackWhatWasWritten) {
  const std::vector<SeriesColumn> columns = {
      {"strain", "1", "shear strain", {0.0, 0.005, 0.01}},
      {"mu_s", "1", "slip friction", {0.1, std::nan(""), 0.3}}};
  const std::string file = path("series.h5");
  write_series(file, columns, json{{"steps", 1200}});
  const std::vector<SeriesColumn> back = read_series(file);  // name order
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].name, "mu_s");
  EXPECT_EQ(back[0].description, "slip friction");
  EXPECT_EQ(back[0].values[0], 0.1);
  EXPECT_TRUE(std::isnan(back[0].values[1]));
  EXPECT_EQ(back[1].name, "strain");
  EXPECT_EQ(back[1].unit, "1");
  EXPECT_EQ(back[1].values, columns[0].values);
  EXPECT_THROW(read_series(path("missing.h5")), std::runtime_error);
}

TEST_F(H5IoTest, SnapshotHasH5AndXdmfSidecar) {
  Snapshot s;
  s.strain = -0.05;  // cyclic, on the way back: the time axis is the strain travelled
  s.travelled_strain = 0.25;
  s.time = 1.5e-3;
  s.step = 42;
  s.box.size = {2e-3, 3e-3, 1e-3};
  s.box.periodic = {true, false, true};
  for (int i = 0; i < 3; ++i) {
    s.x.push_back({0.001 * i, 0.002, 0.003});
    s.v.push_back({0.1, -0.1 * i, 0});
    s.w.push_back({0, 0, 10.0 * i});
    s.r.push_back(1e-4);
    s.group.push_back(static_cast<std::uint8_t>(i));
    std::array<double, 9> sig{};
    sig[0] = sig[4] = sig[8] = -7e5 + i;
    s.stress.push_back(sig);
    s.sigma_max.push_back(-7e5 + i);
  }
  const std::string h5 = path("snap_0001.h5");
  write_snapshot(h5, s);
  const auto [code, out] = run("h5dump -H '" + h5 + "'", path("dump.txt"));
  EXPECT_EQ(code, 0) << out;
  for (const char* name : {"positions", "velocities", "angular_velocities", "radius", "group",
                           "stress", "sigma_max"}) {
    EXPECT_NE(out.find("DATASET \"" + std::string(name) + "\""), std::string::npos) << name;
  }
  const std::string xmf = path("snap_0001.xmf");
  ASSERT_TRUE(fs::exists(xmf));
  const std::string text = read_text(xmf);
  EXPECT_NE(text.find("snap_0001.h5:/positions"), std::string::npos) << text;
  EXPECT_EQ(text.find(dir_.string()), std::string::npos) << "the .h5 must be referred to by name";
  EXPECT_NE(text.find("NumberOfElements=\"3\""), std::string::npos) << text;
  EXPECT_NE(text.find("AttributeType=\"Tensor\""), std::string::npos) << text;
  // meshio.read takes a single grid with no <Time> or <Information>; the values are in
  // the .h5 root attributes, and repeated in a comment for a reader of the text.
  EXPECT_EQ(text.find("<Time"), std::string::npos) << text;
  EXPECT_EQ(text.find("<Information"), std::string::npos) << text;
  EXPECT_NE(text.find("box_size_m 0.002 0.0030000000000000001 0.001; periodic 1 0 1;"),
            std::string::npos)
      << text;
  for (const char* attr :
       {"strain", "travelled_strain", "time", "step", "box_size_m", "periodic"}) {
    EXPECT_NE(out.find("ATTRIBUTE \"" + std::string(attr) + "\""), std::string::npos) << attr;
  }

  // A temporal collection of two snapshots, timed by the strain each .h5 records.
  s.travelled_strain = 0.5;
  s.time = 3e-3;
  write_snapshot(path("snap_0002.h5"), s);
  const std::string coll = path("snapshots.xmf");
  write_snapshot_collection(coll, {h5, path("snap_0002.xmf")});
  const std::string ctext = read_text(coll);
  EXPECT_NE(ctext.find("CollectionType=\"Temporal\""), std::string::npos) << ctext;
  EXPECT_NE(ctext.find(">snap_0001.h5:/positions<"), std::string::npos) << ctext;
  EXPECT_NE(ctext.find(">snap_0002.h5:/positions<"), std::string::npos) << ctext;
  const auto first = ctext.find("<Time Value=\"0.25\"/>"),
             second = ctext.find("<Time Value=\"0.5\"/>");
  ASSERT_NE(second, std::string::npos) << ctext;
  EXPECT_LT(first, second) << ctext;
  EXPECT_NE(ctext.find("<Information Name=\"time\" Value=\"0.0030000000000000001\"/>"),
            std::string::npos)
      << ctext;
  EXPECT_NE(ctext.find("<Information Name=\"strain\" Value=\"-0.050000000000000003\"/>"),
            std::string::npos)
      << ctext;
  EXPECT_NE(ctext.find("<Information Name=\"periodic\" Value=\"1 0 1\"/>"), std::string::npos)
      << ctext;
}

// A run begun by an earlier binary and resumed by this one has snapshots without
// travelled_strain and the box: the collection still comes out, timed by |strain|.
TEST_F(H5IoTest, CollectionTakesSnapshotsOfTheEarlierFormat) {
  Snapshot s;
  s.strain = s.travelled_strain = 0.125;
  s.x = {{0, 0, 0}};
  s.v = s.w = s.x;
  s.r = {1e-4};
  s.group = {0};
  s.stress = {{}};
  s.sigma_max = {0};
  const std::string h5 = path("old.h5");
  write_snapshot(h5, s);
  {
    H5::H5File f(h5, H5F_ACC_RDWR);
    H5::Group root = f.openGroup("/");
    for (const char* name : {"travelled_strain", "box_size_m", "periodic"}) root.removeAttr(name);
  }
  write_snapshot_collection(path("collection.xmf"), {h5});
  const std::string text = read_text(path("collection.xmf"));
  EXPECT_NE(text.find("<Time Value=\"0.125\"/>"), std::string::npos) << text;
  EXPECT_EQ(text.find("box_size_m"), std::string::npos) << text;
}

// A specimen file from elsewhere cannot make the reader allocate without bound: the
// particle and contact counts are checked from the dataset extents before any read.
// (The datasets are chunked and never written, so the files stay tiny.)
TEST_F(H5IoTest, OversizedSpecimenIsRefusedBeforeReading) {
  const auto replace_with_unwritten = [](const std::string& file, const std::string& group,
                                         const std::string& name, hsize_t rows, hsize_t cols,
                                         const H5::PredType& type) {
    H5::H5File f(file, H5F_ACC_RDWR);
    H5::Group g = f.openGroup(group);
    g.unlink(name);
    const hsize_t dims[2] = {rows, cols}, chunk[2] = {std::min<hsize_t>(rows, 1024), cols};
    H5::DSetCreatPropList plist;
    plist.setChunk(cols > 1 ? 2 : 1, chunk);
    g.createDataSet(name, type, H5::DataSpace(cols > 1 ? 2 : 1, dims), plist);
  };
  const auto refusal = [](const std::string& file) {
    try {
      read_specimen(file);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string particles = path("many-particles.h5");
  write_specimen(particles, make_state(), json::object());
  replace_with_unwritten(particles, "/system/particles", "x", 2000001, 3, H5::PredType::IEEE_F64LE);
  EXPECT_LT(fs::file_size(particles), 1u << 20);
  const std::string too_many_particles = refusal(particles);
  EXPECT_NE(too_many_particles.find("/system/particles/x: 2000001 particles, above the limit of "
                                    "2000000"),
            std::string::npos)
      << too_many_particles;

  const std::string contacts = path("many-contacts.h5");
  write_specimen(contacts, make_state(4), json::object());
  replace_with_unwritten(contacts, "/system/contacts", "i", 4 * 64 + 1, 1, H5::PredType::STD_I32LE);
  const std::string too_many_contacts = refusal(contacts);
  EXPECT_NE(too_many_contacts.find("257 contacts for 4 particles, above the limit of 64 per "
                                   "particle"),
            std::string::npos)
      << too_many_contacts;
}

}  // namespace
}  // namespace gransweep
