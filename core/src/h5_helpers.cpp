// The non-template HDF5 wrappers of h5_helpers.hpp, and the atomic whole-file write.
#include "h5_helpers.hpp"

#include <fcntl.h>
#include <unistd.h>

#include "gransweep/atomic_file.hpp"

namespace gransweep::hdf5 {
namespace {

namespace fs = std::filesystem;

// Flushes path's data to disk (best effort for the directory entry).
void sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

H5::StrType utf8_string() {
  H5::StrType t(PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

}  // namespace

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

std::string child_path(const H5::H5Object& parent, const std::string& name) {
  std::string p = parent.getObjName();
  return (p == "/" ? "" : p) + "/" + name;
}

void check_name(const std::string& name, const std::string& what) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos) {
    throw std::invalid_argument(what + ": invalid dataset name '" + name + "'");
  }
}

// ---- datasets ------------------------------------------------------------------------

H5::DataSet write_vec3s(const H5::Group& g, const std::string& name, const std::vector<Vec3>& v) {
  std::vector<double> flat(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (int k = 0; k < 3; ++k) flat[3 * i + k] = v[i][k];
  }
  return write_array(g, name, flat.data(), v.size(), 3);
}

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

std::vector<Vec3> read_vec3s(const H5::Group& g, const std::string& name, long long rows) {
  const std::vector<double> flat = read_array<double>(g, name, 3, rows);
  std::vector<Vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

// ---- attributes and strings ----------------------------------------------------------

void write_attr_string(const H5::H5Object& o, const std::string& name, const std::string& s) {
  const H5::StrType t = utf8_string();
  o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR)).write(t, s);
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

// ---- files ---------------------------------------------------------------------------

H5::FileAccPropList file_access() {
  H5::FileAccPropList fapl;
  fapl.setFileLocking(true, true);
  return fapl;
}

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

}  // namespace gransweep::hdf5
