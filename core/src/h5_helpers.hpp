// HDF5 wrappers shared by the state, series and snapshot files: typed datasets and
// attributes, untimed objects, and whole-file atomic writes and guarded reads.
// Private to core/src, and the only header that includes <H5Cpp.h>.
#pragma once

#include <H5Cpp.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "gransweep/vec.hpp"

// Its own namespace: generic names such as write_vector and check_name, shared by files,
// must not collide with the rest of gransweep.
namespace gransweep::hdf5 {

using H5::PredType;

// HDF5 stamps every object header with creation and modification times by default; off,
// the same data always gives the same file bytes (so a run's outputs can be checked
// against the sha256 its summary records, and two runs compared with cmp).
const H5::DSetCreatPropList& untimed_dataset();
// A child group, likewise without times.
H5::Group create_group(const H5::Group& parent, const std::string& name);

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

// The full path of parent's child `name`, for error messages.
std::string child_path(const H5::H5Object& parent, const std::string& name);

// Only a type of the same class and size reads back exactly (no silent f32 -> f64).
template <class T>
void check_type(const H5::DataType& t, const std::string& where) {
  if (t.getClass() != H5T<T>::kClass || t.getSize() != sizeof(T)) {
    throw std::runtime_error(where + ": stored type does not match (expected " +
                             std::to_string(8 * sizeof(T)) + "-bit " +
                             (H5T<T>::kClass == H5T_FLOAT ? "float" : "integer") + ")");
  }
}

// A link name HDF5 can hold as one child (no path separators, not "." ).
void check_name(const std::string& name, const std::string& what);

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

H5::DataSet write_vec3s(const H5::Group& g, const std::string& name, const std::vector<Vec3>& v);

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
std::size_t dataset_rows(const H5::Group& g, const std::string& name);

std::vector<Vec3> read_vec3s(const H5::Group& g, const std::string& name, long long rows = -1);

// ---- attributes and strings ----------------------------------------------------------

template <class T>
void write_attr(const H5::H5Object& o, const std::string& name, const T* v, hsize_t n = 0) {
  H5::DataSpace space = n == 0 ? H5::DataSpace(H5S_SCALAR) : H5::DataSpace(1, &n);
  o.createAttribute(name, H5T<T>::file(), space).write(H5T<T>::mem(), v);
}

void write_attr_string(const H5::H5Object& o, const std::string& name, const std::string& s);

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

std::string read_attr_string(const H5::H5Object& o, const std::string& name);

void write_string_dataset(const H5::Group& g, const std::string& name, const std::string& s);
std::string read_string_dataset(const H5::Group& g, const std::string& name);

// ---- files ---------------------------------------------------------------------------

// File locking where the file system has it, and none (instead of an error) on those
// without it, such as some NFS and Lustre mounts of cluster nodes.
H5::FileAccPropList file_access();

// Writes an HDF5 file atomically: fill(file) builds it in memory (HDF5's core driver),
// then its image goes to disk through write_file_atomically (temp file, fsync, rename).
// HDF5 never writes the disk itself: a full disk or a size limit is then a plain system
// error ("No space left on device"), never a half-closed HDF5 file (HDF5 1.10 crashes
// when it closes a file whose flush failed). Any failure throws naming `what` and path.
void write_h5_atomically(const std::string& path, const std::string& what,
                         const std::function<void(H5::H5File&)>& fill);

// Opens an HDF5 file for reading and runs read(file); every failure becomes a
// runtime_error that names `what` and the path.
template <class R>
R read_h5(const std::string& path, const std::string& what,
          const std::function<R(const H5::Group&)>& read) {
  namespace fs = std::filesystem;
  using nlohmann::json;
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

}  // namespace gransweep::hdf5
