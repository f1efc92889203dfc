#include "gransweep/h5_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "gransweep/json_input.hpp"
#include "gransweep/run_limits.hpp"
#include "gransweep/summary.hpp"  // write_file_atomically, for the .xmf text

namespace gransweep {
namespace {

using H5::PredType;
using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kFormatVersion = 1;

// Lossless means every field is in the file: these fail to compile when a field is added
// to one of the structs, so that it gets added to the layout (and the test) too.
static_assert(sizeof(EnergyLedger) == 23 * sizeof(double), "update for_each_ledger_field");
// ContactState::sliding is not written: it is derived, and set again by the next step.
static_assert(sizeof(ContactState) == 15 * sizeof(double), "update the contact datasets");
static_assert(sizeof(Particles) == 10 * sizeof(std::vector<double>), "update G/particles");
static_assert(sizeof(SystemState) == sizeof(Box) + sizeof(Particles) +
                                         3 * sizeof(std::vector<double>) + sizeof(EnergyLedger) +
                                         2 * sizeof(std::uint64_t),
              "update write_system_state / read_system_state");

// HDF5 stamps every object header with creation and modification times by default; off,
// the same data always gives the same file bytes (so a run's outputs can be checked
// against the sha256 its summary records, and two runs compared with cmp).
const H5::DSetCreatPropList& untimed_dataset() {
  static const H5::DSetCreatPropList plist = [] {
    H5::DSetCreatPropList p;
    H5Pset_obj_track_times(p.getId(), false);
    return p;
  }();
  return plist;
}

H5::Group create_group(const H5::Group& parent, const std::string& name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, false);
  const hid_t id = H5Gcreate2(parent.getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("create_group", "cannot create group " + name);
  H5::Group g(id);  // holds its own reference to id
  H5Idec_ref(id);
  return g;
}

// File and memory types per C++ type. The file types are fixed little-endian IEEE / two's
// complement, so a file reads back the same bits on any machine.
template <class T>
struct H5T;
template <>
struct H5T<double> {
  static const H5::PredType& file() { return PredType::IEEE_F64LE; }
  static const H5::PredType& mem() { return PredType::NATIVE_DOUBLE; }
  static constexpr H5T_class_t kClass = H5T_FLOAT;
};
template <>
struct H5T<std::int32_t> {
  static const H5::PredType& file() { return PredType::STD_I32LE; }
  static const H5::PredType& mem() { return PredType::NATIVE_INT32; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct H5T<std::uint8_t> {
  static const H5::PredType& file() { return PredType::STD_U8LE; }
  static const H5::PredType& mem() { return PredType::NATIVE_UINT8; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct H5T<std::uint64_t> {
  static const H5::PredType& file() { return PredType::STD_U64LE; }
  static const H5::PredType& mem() { return PredType::NATIVE_UINT64; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct H5T<std::int64_t> {
  static const H5::PredType& file() { return PredType::STD_I64LE; }
  static const H5::PredType& mem() { return PredType::NATIVE_INT64; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};

std::string child_path(const H5::H5Object& parent, const std::string& name) {
  std::string p = parent.getObjName();
  return (p == "/" ? "" : p) + "/" + name;
}

// Only a type of the same class and size reads back exactly (no silent f32 -> f64).
template <class T>
void check_type(const H5::DataType& t, const std::string& where) {
  if (t.getClass() != H5T<T>::kClass || t.getSize() != sizeof(T)) {
    throw std::runtime_error(where + ": stored type does not match (expected " +
                             std::to_string(8 * sizeof(T)) + "-bit " +
                             (H5T<T>::kClass == H5T_FLOAT ? "float" : "integer") + ")");
  }
}

// ---- datasets ------------------------------------------------------------------------

// rows x cols dataset (cols == 0: 1-D of rows). Zero rows give an empty dataset.
template <class T>
H5::DataSet write_array(const H5::Group& g, const std::string& name, const T* data, hsize_t rows,
                        hsize_t cols = 0) {
  const hsize_t dims[2] = {rows, cols};
  H5::DataSpace space(cols == 0 ? 1 : 2, dims);
  H5::DataSet ds = g.createDataSet(name, H5T<T>::file(), space, untimed_dataset());
  if (rows > 0) ds.write(data, H5T<T>::mem());
  return ds;
}

template <class T>
H5::DataSet write_vector(const H5::Group& g, const std::string& name, const std::vector<T>& v) {
  return write_array(g, name, v.data(), v.size());
}

H5::DataSet write_vec3s(const H5::Group& g, const std::string& name, const std::vector<Vec3>& v) {
  std::vector<double> flat(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (int k = 0; k < 3; ++k) flat[3 * i + k] = v[i][k];
  }
  return write_array(g, name, flat.data(), v.size(), 3);
}

// Reads a dataset of `cols` columns (0: 1-D) with any number of rows, or exactly
// `rows` rows when rows >= 0. Errors name the dataset.
template <class T>
std::vector<T> read_array(const H5::Group& g, const std::string& name, hsize_t cols,
                          long long rows = -1) {
  const std::string where = "dataset " + child_path(g, name);
  if (!g.nameExists(name)) throw std::runtime_error(where + ": missing");
  try {
    H5::DataSet ds = g.openDataSet(name);
    check_type<T>(ds.getDataType(), where);
    H5::DataSpace space = ds.getSpace();
    const int rank = space.getSimpleExtentNdims();
    hsize_t dims[2] = {0, 0};
    if (rank != (cols == 0 ? 1 : 2)) throw std::runtime_error(where + ": wrong rank");
    space.getSimpleExtentDims(dims);
    if (cols != 0 && dims[1] != cols) {
      throw std::runtime_error(where + ": expected " + std::to_string(cols) + " columns, got " +
                               std::to_string(dims[1]));
    }
    if (rows >= 0 && dims[0] != static_cast<hsize_t>(rows)) {
      throw std::runtime_error(where + ": expected " + std::to_string(rows) + " rows, got " +
                               std::to_string(dims[0]));
    }
    std::vector<T> out(dims[0] * (cols == 0 ? 1 : cols));
    if (!out.empty()) ds.read(out.data(), H5T<T>::mem());
    return out;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(where + ": " + e.getDetailMsg());
  }
}

// Rows of a dataset, without reading it.
std::size_t dataset_rows(const H5::Group& g, const std::string& name) {
  const std::string where = "dataset " + child_path(g, name);
  if (!g.nameExists(name)) throw std::runtime_error(where + ": missing");
  const H5::DataSpace space = g.openDataSet(name).getSpace();
  hsize_t dims[2] = {0, 0};
  if (space.getSimpleExtentNdims() < 1 || space.getSimpleExtentNdims() > 2) {
    throw std::runtime_error(where + ": wrong rank");
  }
  space.getSimpleExtentDims(dims);
  return dims[0];
}

std::vector<Vec3> read_vec3s(const H5::Group& g, const std::string& name, long long rows = -1) {
  const std::vector<double> flat = read_array<double>(g, name, 3, rows);
  std::vector<Vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

// ---- attributes and strings ----------------------------------------------------------

H5::StrType utf8_string() {
  H5::StrType t(PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

template <class T>
void write_attr(const H5::H5Object& o, const std::string& name, const T* v, hsize_t n = 0) {
  H5::DataSpace space = n == 0 ? H5::DataSpace(H5S_SCALAR) : H5::DataSpace(1, &n);
  o.createAttribute(name, H5T<T>::file(), space).write(H5T<T>::mem(), v);
}

void write_attr_string(const H5::H5Object& o, const std::string& name, const std::string& s) {
  const H5::StrType t = utf8_string();
  o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR)).write(t, s);
}

// Reads an attribute of n values (n == 0: scalar) into v.
template <class T>
void read_attr(const H5::H5Object& o, const std::string& name, T* v, hsize_t n = 0) {
  const std::string where = "attribute " + o.getObjName() + "@" + name;
  if (!o.attrExists(name)) throw std::runtime_error(where + ": missing");
  try {
    H5::Attribute a = o.openAttribute(name);
    check_type<T>(a.getDataType(), where);
    const hssize_t count = a.getSpace().getSimpleExtentNpoints();
    if (count != static_cast<hssize_t>(n == 0 ? 1 : n)) {
      throw std::runtime_error(where + ": expected " + std::to_string(n == 0 ? 1 : n) +
                               " values, got " + std::to_string(count));
    }
    a.read(H5T<T>::mem(), v);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(where + ": " + e.getDetailMsg());
  }
}

template <class T>
T read_scalar_attr(const H5::H5Object& o, const std::string& name) {
  T v{};
  read_attr(o, name, &v);
  return v;
}

std::string read_attr_string(const H5::H5Object& o, const std::string& name) {
  const std::string where = "attribute " + o.getObjName() + "@" + name;
  if (!o.attrExists(name)) throw std::runtime_error(where + ": missing");
  try {
    H5::Attribute a = o.openAttribute(name);
    std::string s;
    a.read(a.getStrType(), s);
    return s;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(where + ": " + e.getDetailMsg());
  }
}

void write_string_dataset(const H5::Group& g, const std::string& name, const std::string& s) {
  const H5::StrType t = utf8_string();
  g.createDataSet(name, t, H5::DataSpace(H5S_SCALAR), untimed_dataset()).write(s, t);
}

std::string read_string_dataset(const H5::Group& g, const std::string& name) {
  const std::string where = "dataset " + child_path(g, name);
  if (!g.nameExists(name)) throw std::runtime_error(where + ": missing");
  try {
    H5::DataSet ds = g.openDataSet(name);
    if (ds.getTypeClass() != H5T_STRING) throw std::runtime_error(where + ": not a string");
    std::string s;
    ds.read(s, ds.getStrType());
    return s;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(where + ": " + e.getDetailMsg());
  }
}

// ---- the ledger ----------------------------------------------------------------------

// The ledger's fields by name, so writing and reading cannot drift apart. A field added
// after files were first written is marked kAddedLater: an older file lacks it, and it
// reads as zero.
constexpr bool kAddedLater = true;
template <class L, class F1, class F4>
void for_each_ledger_field(L& l, F1 scalar, F4 modes) {
  scalar("work_in", l.work_in, false);
  scalar("work_gravity", l.work_gravity, kAddedLater);
  scalar("kinetic_initial", l.kinetic_initial, false);
  scalar("kinetic_translational", l.kinetic_translational, false);
  scalar("kinetic_rotational", l.kinetic_rotational, false);
  modes("stored_initial", l.stored_initial);
  modes("stored", l.stored);
  modes("contact_work", l.contact_work);
  scalar("damped_normal", l.damped_normal, false);
  scalar("damped_tangential", l.damped_tangential, false);
  scalar("normal_loading_work", l.normal_loading_work, kAddedLater);
  scalar("tangential_limit_work", l.tangential_limit_work, kAddedLater);
  scalar("max_abs_residual", l.max_abs_residual, false);
  scalar("max_scale", l.max_scale, false);
}

void write_ledger(const H5::Group& g, const EnergyLedger& l) {
  for_each_ledger_field(
      l, [&](const char* n, const double& v, bool) { write_attr(g, n, &v); },
      [&](const char* n, const ModeEnergies& m) {
        double v[kModeCount];
        for (std::size_t k = 0; k < kModeCount; ++k) v[k] = m[k];
        write_attr(g, n, v, kModeCount);
      });
  write_attr_string(g, "mode_order", energy_mode_names());
}

EnergyLedger read_ledger(const H5::Group& g) {
  // The per-mode attributes hold the modes of the build that wrote them.
  if (const std::string found = read_attr_string(g, "mode_order"); found != energy_mode_names()) {
    throw std::runtime_error("attribute " + g.getObjName() + "@mode_order: \"" + found +
                             "\", where this build's energy modes are \"" + energy_mode_names() +
                             "\"");
  }
  EnergyLedger l;
  for_each_ledger_field(
      l,
      [&](const char* n, double& v, bool added_later) {
        if (added_later && !g.attrExists(n)) return void(v = 0);
        read_attr(g, n, &v);
      },
      [&](const char* n, ModeEnergies& m) {
        double v[kModeCount];
        read_attr(g, n, v, kModeCount);
        for (std::size_t k = 0; k < kModeCount; ++k) m[k] = v[k];
      });
  return l;
}

// ---- JSON meta -----------------------------------------------------------------------

// True when b (parsed from a's text) holds a's values bit for bit. Integers may change
// signedness on the way (5 -> unsigned 5), which is harmless; doubles must not change.
bool same_bits(const json& a, const json& b) {
  if (a.is_number_float()) {
    return b.is_number_float() && std::bit_cast<std::uint64_t>(a.get<double>()) ==
                                      std::bit_cast<std::uint64_t>(b.get<double>());
  }
  if (a.is_object()) {
    if (!b.is_object() || a.size() != b.size()) return false;
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key()) || !same_bits(it.value(), b.at(it.key()))) return false;
    }
    return true;
  }
  if (a.is_array()) {
    if (!b.is_array() || a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!same_bits(a[i], b[i])) return false;
    }
    return true;
  }
  return a == b;
}

// JSON text of meta, checked to parse back bit-exactly (it does not for NaN or inf,
// which JSON writes as null).
std::string exact_json_text(const json& meta, const std::string& what) {
  std::string text;
  try {
    text = meta.dump();
  } catch (const json::exception& e) {  // e.g. a string that is not UTF-8
    throw std::invalid_argument(what + ": meta cannot be written as JSON: " + e.what());
  }
  if (!same_bits(meta, json::parse(text))) {
    throw std::invalid_argument(what +
                                ": meta does not survive JSON text (NaN or infinity?); "
                                "store such numbers in arrays");
  }
  return text;
}

// ---- files ---------------------------------------------------------------------------

// Flushes path's data to disk (best effort for the directory entry).
void sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// File locking where the file system has it, and none (instead of an error) on those
// without it, such as some NFS and Lustre mounts of cluster nodes.
H5::FileAccPropList file_access() {
  H5::FileAccPropList fapl;
  fapl.setFileLocking(true, true);
  return fapl;
}

// Writes an HDF5 file atomically: fill(file) builds it in memory (HDF5's core driver),
// then its image goes to disk through write_file_atomically (temp file, fsync, rename).
// HDF5 never writes the disk itself: a full disk or a size limit is then a plain system
// error ("No space left on device"), never a half-closed HDF5 file (HDF5 1.10 crashes
// when it closes a file whose flush failed). Any failure throws naming `what` and path.
void write_h5_atomically(const std::string& path, const std::string& what,
                         const std::function<void(H5::H5File&)>& fill) {
  H5::Exception::dontPrint();
  std::string image;
  try {
    H5::FileAccPropList fapl;
    H5Pset_fapl_core(fapl.getId(), 1 << 20, /*backing_store=*/false);
    H5::H5File f(path + ".image", H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, fapl);
    fill(f);  // every object fill opened is closed when it returns
    f.flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(f.getId(), nullptr, 0);
    if (size < 0) throw H5::FileIException("H5Fget_file_image", "no file image");
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(f.getId(), image.data(), image.size()) != size) {
      throw H5::FileIException("H5Fget_file_image", "short file image");
    }
    f.close();
  } catch (const H5::Exception& e) {
    throw std::runtime_error(what + " " + path + ": cannot build the file (" + e.getDetailMsg() +
                             ")");
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(what + " " + path + ": cannot write: " + e.what());
  }
  try {
    write_file_atomically(path, image);
  } catch (const std::exception& e) {
    throw std::runtime_error(what + " " + path + ": " + e.what());
  }
  const fs::path parent = fs::path(path).parent_path();
  sync_path(parent.empty() ? "." : parent.string(), true);
}

// Opens an HDF5 file for reading and runs read(file); every failure becomes a
// runtime_error that names `what` and the path.
template <class R>
R read_h5(const std::string& path, const std::string& what,
          const std::function<R(const H5::Group&)>& read) {
  H5::Exception::dontPrint();
  // Filter plugins are code: an inherited HDF5_PLUGIN_PATH must not load any while a
  // specimen file from elsewhere is read (gransweep writes no filtered datasets).
  H5PLset_loading_state(0);
  if (!fs::exists(path)) throw std::runtime_error(what + " " + path + ": no such file");
  std::unique_ptr<H5::H5File> f;
  try {
    f = std::make_unique<H5::H5File>(path, H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT,
                                     file_access());
  } catch (const H5::Exception&) {
    throw std::runtime_error(what + " " + path +
                             ": not a readable HDF5 file (corrupt or truncated)");
  }
  try {
    return read(f->openGroup("/"));  // f closes when this returns or throws
  } catch (const H5::Exception& e) {
    throw std::runtime_error(what + " " + path + ": " + e.getDetailMsg());
  } catch (const json::exception& e) {
    throw std::runtime_error(what + " " + path + ": /meta is not valid JSON: " + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(what + " " + path + ": " + e.what());
  }
}

// The /system + /meta part shared by checkpoints and specimens.
void write_state_and_meta(const H5::Group& root, const std::string& kind, const SystemState& s,
                          const std::string& meta_text) {
  write_attr_string(root, "kind", kind);
  write_attr(root, "format_version", &kFormatVersion);
  H5::Group sys = create_group(root, "system");
  write_system_state(sys, s);
  write_string_dataset(root, "meta", meta_text);
}

void check_kind(const H5::Group& root, const std::string& kind) {
  const std::string found = read_attr_string(root, "kind");
  if (found != kind) throw std::runtime_error("is a " + found + " file, not a " + kind);
}

// A link name HDF5 can hold as one child (no path separators, not "." ).
void check_name(const std::string& name, const std::string& what) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos) {
    throw std::invalid_argument(what + ": invalid dataset name '" + name + "'");
  }
}

}  // namespace

// ---- SystemState ---------------------------------------------------------------------

void write_system_state(H5::Group& g, const SystemState& s) {
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  const bool consistent = p.v.size() == n && p.w.size() == n && p.f.size() == n &&
                          p.t.size() == n && p.r.size() == n && p.m.size() == n &&
                          p.inv_m.size() == n && p.inertia.size() == n &&
                          p.inv_inertia.size() == n && (s.group.empty() || s.group.size() == n);
  if (!consistent)
    throw std::invalid_argument("write_system_state: particle arrays differ in size");

  write_attr_string(g, "format", "gransweep-system-state");
  write_attr(g, "format_version", &kFormatVersion);
  write_attr(g, "neighbor_builds", &s.neighbor_builds);
  write_attr(g, "step", &s.step);

  H5::Group box = create_group(g, "box");
  write_array(box, "size", s.box.size.data(), 3);
  const std::uint8_t periodic[3] = {s.box.periodic[0], s.box.periodic[1], s.box.periodic[2]};
  write_array(box, "periodic", periodic, 3);

  H5::Group pg = create_group(g, "particles");
  write_vec3s(pg, "x", p.x);
  write_vec3s(pg, "v", p.v);
  write_vec3s(pg, "w", p.w);
  write_vec3s(pg, "f", p.f);
  write_vec3s(pg, "t", p.t);
  write_vector(pg, "r", p.r);
  write_vector(pg, "m", p.m);
  write_vector(pg, "inv_m", p.inv_m);
  write_vector(pg, "inertia", p.inertia);
  write_vector(pg, "inv_inertia", p.inv_inertia);
  write_vector(g, "group", s.group);
  write_vec3s(g, "x_at_build", s.x_at_build);

  // Contacts as parallel arrays, one dataset per history entry by its name
  // (GRANSWEEP_CONTACT_HISTORY): Contact has padding, so it is not written as raw bytes.
  const std::size_t nc = s.contacts.size();
  std::vector<std::int32_t> ci(nc), cj(nc);
  std::vector<std::uint8_t> touching(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    ci[k] = s.contacts[k].i;
    cj[k] = s.contacts[k].j;
    touching[k] = s.contacts[k].state.touching ? 1 : 0;
  }
  H5::Group cg = create_group(g, "contacts");
  write_vector(cg, "i", ci);
  write_vector(cg, "j", cj);
  const auto write_entry = [&](const char* name, auto member) {
    using Value = std::decay_t<decltype(ContactState{}.*member)>;
    std::vector<Value> column(nc);
    for (std::size_t k = 0; k < nc; ++k) column[k] = s.contacts[k].state.*member;
    if constexpr (std::is_same_v<Value, Vec3>) {
      write_vec3s(cg, name, column);
    } else {
      write_vector(cg, name, column);
    }
  };
#define GRANSWEEP_WRITE_ENTRY(kind, name) write_entry(#name, &ContactState::name);
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_WRITE_ENTRY)
#undef GRANSWEEP_WRITE_ENTRY
  write_vector(cg, "touching", touching);

  H5::Group lg = create_group(g, "ledger");
  write_ledger(lg, s.ledger);
}

SystemState read_system_state(const H5::Group& g) {
  H5::Exception::dontPrint();
  SystemState s;
  s.neighbor_builds = read_scalar_attr<std::uint64_t>(g, "neighbor_builds");
  s.step = read_scalar_attr<std::uint64_t>(g, "step");

  const auto open = [&](const char* name) {
    if (!g.nameExists(name)) throw std::runtime_error("group " + child_path(g, name) + ": missing");
    return g.openGroup(name);
  };

  const H5::Group box = open("box");
  const std::vector<double> size = read_array<double>(box, "size", 0, 3);
  const std::vector<std::uint8_t> periodic = read_array<std::uint8_t>(box, "periodic", 0, 3);
  s.box.size = {size[0], size[1], size[2]};
  for (int k = 0; k < 3; ++k) s.box.periodic[k] = periodic[k] != 0;

  const H5::Group pg = open("particles");
  // A file from elsewhere must not make the reader allocate without bound.
  const std::size_t particles = dataset_rows(pg, "x");
  if (particles > static_cast<std::size_t>(kMaxShearParticles)) {
    throw std::runtime_error("dataset " + child_path(pg, "x") + ": " + std::to_string(particles) +
                             " particles, above the limit of " +
                             std::to_string(kMaxShearParticles));
  }
  Particles& p = s.particles;
  p.x = read_vec3s(pg, "x");
  const auto n = static_cast<long long>(p.x.size());
  p.v = read_vec3s(pg, "v", n);
  p.w = read_vec3s(pg, "w", n);
  p.f = read_vec3s(pg, "f", n);
  p.t = read_vec3s(pg, "t", n);
  p.r = read_array<double>(pg, "r", 0, n);
  p.m = read_array<double>(pg, "m", 0, n);
  p.inv_m = read_array<double>(pg, "inv_m", 0, n);
  p.inertia = read_array<double>(pg, "inertia", 0, n);
  p.inv_inertia = read_array<double>(pg, "inv_inertia", 0, n);
  s.group = read_array<std::uint8_t>(g, "group", 0);
  if (!s.group.empty() && static_cast<long long>(s.group.size()) != n) {
    throw std::runtime_error("dataset " + child_path(g, "group") + ": expected " +
                             std::to_string(n) + " rows (or 0), got " +
                             std::to_string(s.group.size()));
  }
  s.x_at_build = read_vec3s(g, "x_at_build");

  const H5::Group cg = open("contacts");
  const std::size_t contacts = dataset_rows(cg, "i");
  if (contacts > static_cast<std::size_t>(kMaxContactsPerParticle) * std::max<std::size_t>(n, 1)) {
    throw std::runtime_error("dataset " + child_path(cg, "i") + ": " + std::to_string(contacts) +
                             " contacts for " + std::to_string(n) +
                             " particles, above the limit of " +
                             std::to_string(kMaxContactsPerParticle) + " per particle");
  }
  const std::vector<std::int32_t> ci = read_array<std::int32_t>(cg, "i", 0);
  const auto nc = static_cast<long long>(ci.size());
  const std::vector<std::int32_t> cj = read_array<std::int32_t>(cg, "j", 0, nc);
  const std::vector<std::uint8_t> touching = read_array<std::uint8_t>(cg, "touching", 0, nc);
  s.contacts.resize(ci.size());
  for (std::size_t k = 0; k < ci.size(); ++k) {
    // Indices out of range would make the kernel read out of bounds: refuse them here.
    if (ci[k] < 0 || ci[k] >= cj[k] || cj[k] >= n) {
      throw std::runtime_error("group " + child_path(g, "contacts") + ": contact " +
                               std::to_string(k) + " has invalid particles (" +
                               std::to_string(ci[k]) + ", " + std::to_string(cj[k]) + ")");
    }
    Contact& c = s.contacts[k];
    c.i = ci[k];
    c.j = cj[k];
    c.state.touching = touching[k] != 0;
  }
  const auto read_entry = [&](const char* name, auto member) {
    using Value = std::decay_t<decltype(ContactState{}.*member)>;
    std::vector<Value> column;
    if constexpr (std::is_same_v<Value, Vec3>) {
      column = read_vec3s(cg, name, nc);
    } else {
      column = read_array<double>(cg, name, 0, nc);
    }
    for (std::size_t k = 0; k < ci.size(); ++k) s.contacts[k].state.*member = column[k];
  };
#define GRANSWEEP_READ_ENTRY(kind, name) read_entry(#name, &ContactState::name);
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_READ_ENTRY)
#undef GRANSWEEP_READ_ENTRY

  s.ledger = read_ledger(open("ledger"));
  return s;
}

// ---- checkpoints and specimens -------------------------------------------------------

void write_checkpoint(const std::string& path, const SystemState& s, const json& meta,
                      const std::map<std::string, std::vector<double>>& arrays) {
  const std::string meta_text = exact_json_text(meta, "checkpoint " + path);
  for (const auto& [name, values] : arrays) check_name(name, "checkpoint " + path);
  write_h5_atomically(path, "checkpoint", [&](H5::H5File& f) {
    const H5::Group root = f.openGroup("/");
    write_state_and_meta(root, "checkpoint", s, meta_text);
    const H5::Group ag = create_group(root, "arrays");
    for (const auto& [name, values] : arrays) write_vector(ag, name, values);
  });
}

Checkpoint read_checkpoint(const std::string& path) {
  return read_h5<Checkpoint>(path, "checkpoint", [](const H5::Group& root) {
    check_kind(root, "checkpoint");
    Checkpoint c;
    if (!root.nameExists("system")) throw std::runtime_error("group /system: missing");
    c.state = read_system_state(root.openGroup("system"));
    c.meta = parse_json_input(read_string_dataset(root, "meta"));
    if (!root.nameExists("arrays")) throw std::runtime_error("group /arrays: missing");
    const H5::Group ag = root.openGroup("arrays");
    for (hsize_t k = 0; k < ag.getNumObjs(); ++k) {
      const std::string name = ag.getObjnameByIdx(k);
      c.arrays[name] = read_array<double>(ag, name, 0);
    }
    return c;
  });
}

void write_specimen(const std::string& path, const SystemState& s, const json& meta) {
  const std::string meta_text = exact_json_text(meta, "specimen " + path);
  write_h5_atomically(path, "specimen", [&](H5::H5File& f) {
    write_state_and_meta(f.openGroup("/"), "specimen", s, meta_text);
  });
}

Specimen read_specimen(const std::string& path) {
  return read_h5<Specimen>(path, "specimen", [](const H5::Group& root) {
    check_kind(root, "specimen");
    if (!root.nameExists("system")) throw std::runtime_error("group /system: missing");
    return Specimen{read_system_state(root.openGroup("system")),
                    parse_json_input(read_string_dataset(root, "meta"))};
  });
}

// ---- series --------------------------------------------------------------------------

void write_series(const std::string& path, const std::vector<SeriesColumn>& columns,
                  const json& attributes) {
  const std::string what = "series " + path;
  if (!attributes.is_object()) throw std::invalid_argument(what + ": attributes must be an object");
  std::set<std::string> names;
  for (const SeriesColumn& c : columns) {
    check_name(c.name, what);
    if (!names.insert(c.name).second)
      throw std::invalid_argument(what + ": duplicate column " + c.name);
    if (c.values.size() != columns.front().values.size()) {
      throw std::invalid_argument(
          what + ": column " + c.name + " has " + std::to_string(c.values.size()) + " values, " +
          columns.front().name + " has " + std::to_string(columns.front().values.size()));
    }
  }
  write_h5_atomically(path, "series", [&](H5::H5File& f) {
    const H5::Group root = f.openGroup("/");
    for (auto it = attributes.begin(); it != attributes.end(); ++it) {
      const json& v = it.value();
      if (v.is_string()) {
        write_attr_string(root, it.key(), v.get<std::string>());
      } else if (v.is_number_unsigned()) {
        const auto u = v.get<std::uint64_t>();
        write_attr(root, it.key(), &u);
      } else if (v.is_number_integer()) {
        const auto i = v.get<std::int64_t>();
        write_attr(root, it.key(), &i);
      } else if (v.is_number_float()) {
        const auto d = v.get<double>();
        write_attr(root, it.key(), &d);
      } else if (v.is_boolean()) {
        const std::uint8_t b = v.get<bool>() ? 1 : 0;
        write_attr(root, it.key(), &b);
      } else {
        write_attr_string(root, it.key(), v.dump());  // arrays, objects, null: JSON text
      }
    }
    for (const SeriesColumn& c : columns) {
      const H5::DataSet ds = write_vector(root, c.name, c.values);
      write_attr_string(ds, "units", c.unit);
      write_attr_string(ds, "description", c.description);
    }
  });
}

// ---- snapshots -----------------------------------------------------------------------

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// One Uniform grid of n points whose arrays live in h5_ref (a path relative to the .xmf).
// The connectivity is explicit (/point_ids): the Xdmf3 reader builds its cells from the
// topology's values and would otherwise make none.
std::string snapshot_grid(const std::string& name, const std::string& h5_ref, std::size_t n,
                          double time, const std::string& indent) {
  const std::string N = std::to_string(n), ref = xml_escape(h5_ref);
  const auto item = [&](const std::string& dims, const char* type, int precision,
                        const std::string& dataset) {
    return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" +
           std::to_string(precision) + "\" Format=\"HDF\">" + ref + ":/" + dataset + "</DataItem>";
  };
  const auto attribute = [&](const char* attr_name, const char* kind, const std::string& item_xml) {
    return indent + "  <Attribute Name=\"" + attr_name + "\" AttributeType=\"" + kind +
           "\" Center=\"Node\">\n" + indent + "    " + item_xml + "\n" + indent +
           "  </Attribute>\n";
  };
  std::string x = indent + "<Grid Name=\"" + xml_escape(name) + "\" GridType=\"Uniform\">\n";
  x += indent + "  <Time Value=\"" + exact(time) + "\"/>\n";
  x += indent + "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + N +
       "\" NodesPerElement=\"1\">\n" + indent + "    " + item(N, "Int", 4, "point_ids") + "\n" +
       indent + "  </Topology>\n";
  x += indent + "  <Geometry GeometryType=\"XYZ\">\n" + indent + "    " +
       item(N + " 3", "Float", 8, "positions") + "\n" + indent + "  </Geometry>\n";
  x += attribute("radius", "Scalar", item(N, "Float", 8, "radius"));
  x += attribute("sigma_max", "Scalar", item(N, "Float", 8, "sigma_max"));
  x += attribute("velocities", "Vector", item(N + " 3", "Float", 8, "velocities"));
  x += attribute("angular_velocities", "Vector", item(N + " 3", "Float", 8, "angular_velocities"));
  x += attribute("group", "Scalar", item(N, "UChar", 1, "group"));
  x += attribute("stress", "Tensor", item(N + " 9", "Float", 8, "stress"));
  x += indent + "</Grid>\n";
  return x;
}

std::string xdmf_document(const std::string& body) {
  return "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n" + body +
         "  </Domain>\n</Xdmf>\n";
}

std::string with_extension(const std::string& path, const char* ext) {
  return fs::path(path).replace_extension(ext).string();
}

}  // namespace

void write_snapshot(const std::string& h5_path, const Snapshot& s) {
  const std::size_t n = s.x.size();
  if (s.v.size() != n || s.w.size() != n || s.r.size() != n || s.group.size() != n ||
      s.stress.size() != n || s.sigma_max.size() != n) {
    throw std::invalid_argument("snapshot " + h5_path + ": arrays differ in size");
  }
  const std::string xmf_path = with_extension(h5_path, ".xmf");
  if (xmf_path == h5_path)
    throw std::invalid_argument("snapshot " + h5_path + ": is not a .h5 path");

  write_h5_atomically(h5_path, "snapshot", [&](H5::H5File& f) {
    const H5::Group root = f.openGroup("/");
    write_attr(root, "strain", &s.strain);
    write_attr(root, "time", &s.time);
    write_attr(root, "step", &s.step);
    const auto units = [](const H5::DataSet& ds, const char* unit) {
      write_attr_string(ds, "units", unit);
    };
    units(write_vec3s(root, "positions", s.x), "m");
    units(write_vec3s(root, "velocities", s.v), "m/s");
    units(write_vec3s(root, "angular_velocities", s.w), "rad/s");
    units(write_vector(root, "radius", s.r), "m");
    units(write_vector(root, "group", s.group), "1");
    static_assert(sizeof(std::array<double, 9>) == 9 * sizeof(double));  // rows are contiguous
    units(write_array(root, "stress", n ? s.stress.front().data() : nullptr, n, 9), "Pa");
    units(write_vector(root, "sigma_max", s.sigma_max), "Pa");
    std::vector<std::int32_t> ids(n);
    for (std::size_t k = 0; k < n; ++k) ids[k] = static_cast<std::int32_t>(k);
    units(write_vector(root, "point_ids", ids), "1");
  });

  const std::string h5_name = fs::path(h5_path).filename().string();
  write_file_atomically(xmf_path,
                        xdmf_document(snapshot_grid("particles", h5_name, n, s.time, "    ")));
}

void write_snapshot_collection(const std::string& xmf_path,
                               const std::vector<std::pair<double, std::string>>& time_and_files) {
  H5::Exception::dontPrint();
  fs::path dir = fs::path(xmf_path).parent_path();
  if (dir.empty()) dir = ".";
  std::string grids;
  for (std::size_t k = 0; k < time_and_files.size(); ++k) {
    const auto& [time, file] = time_and_files[k];
    const std::string h5 = with_extension(file, ".h5");
    // The particle count comes from the snapshot itself.
    const std::size_t n = read_h5<std::size_t>(
        h5, "snapshot", [](const H5::Group& root) { return dataset_rows(root, "positions"); });
    const std::string ref = fs::absolute(h5)
                                .lexically_normal()
                                .lexically_relative(fs::absolute(dir).lexically_normal())
                                .string();
    grids += snapshot_grid("snapshot_" + std::to_string(k), ref, n, time, "      ");
  }
  write_file_atomically(xmf_path,
                        xdmf_document("    <Grid Name=\"snapshots\" GridType=\"Collection\" "
                                      "CollectionType=\"Temporal\">\n" +
                                      grids + "    </Grid>\n"));
}

}  // namespace gransweep
