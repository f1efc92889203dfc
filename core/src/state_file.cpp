// Checkpoint and specimen files: the SystemState group layout, the exact JSON meta and
// the file root around them (layouts in gransweep/state_file.hpp).
#include "gransweep/state_file.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <type_traits>

#include "gransweep/json_input.hpp"
#include "gransweep/run_limits.hpp"
#include "h5_helpers.hpp"

namespace gransweep {

using namespace hdf5;  // the HDF5 wrappers are this file's vocabulary

namespace {

using nlohmann::json;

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
// SystemStateView (what is written) holds the same parts as SystemState (what is read).
static_assert(sizeof(SystemStateView) == 6 * sizeof(void*) + 2 * sizeof(std::uint64_t),
              "update SystemStateView with SystemState");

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

// ---- SystemState ---------------------------------------------------------------------

void write_system_state(H5::Group& g, const SystemStateView& s) {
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
  // Each column is gathered just before it is written and freed after, so writing
  // needs one column more than the list itself (at most 24 bytes per contact).
  const std::size_t nc = s.contacts.size();
  H5::Group cg = create_group(g, "contacts");
  const auto write_column = [&](const char* name, auto value_of) {
    using Value = std::decay_t<decltype(value_of(s.contacts[0]))>;
    std::vector<Value> column(nc);
    for (std::size_t k = 0; k < nc; ++k) column[k] = value_of(s.contacts[k]);
    if constexpr (std::is_same_v<Value, Vec3>) {
      write_vec3s(cg, name, column);
    } else {
      write_vector(cg, name, column);
    }
  };
  write_column("i", [](const Contact& c) { return c.i; });
  write_column("j", [](const Contact& c) { return c.j; });
#define GRANSWEEP_WRITE_ENTRY(kind, name) \
  write_column(#name, [](const Contact& c) { return c.state.name; });
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_WRITE_ENTRY)
#undef GRANSWEEP_WRITE_ENTRY
  write_column("touching", [](const Contact& c) {
    return static_cast<std::uint8_t>(c.state.touching ? 1 : 0);
  });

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
  s.contacts.reserve(contact_list_capacity(ci.size()));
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

// ---- the file root -------------------------------------------------------------------

// The /system + /meta part shared by checkpoints and specimens.
void write_state_and_meta(const H5::Group& root, const std::string& kind, const SystemStateView& s,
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

}  // namespace

// ---- checkpoints and specimens -------------------------------------------------------

void write_checkpoint(const std::string& path, const SystemStateView& s, const json& meta,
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

void write_specimen(const std::string& path, const SystemStateView& s, const json& meta) {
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

}  // namespace gransweep
