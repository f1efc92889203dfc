// Series files: one HDF5 dataset per time-series column, with units, description and
// the run's root attributes (gransweep/series_file.hpp).
#include "gransweep/series_file.hpp"

#include <cstdint>
#include <set>
#include <stdexcept>

#include "h5_helpers.hpp"

namespace gransweep {

using namespace hdf5;  // the HDF5 wrappers are this file's vocabulary
using nlohmann::json;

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

std::vector<SeriesColumn> read_series(const std::string& path) {
  return read_h5<std::vector<SeriesColumn>>(path, "series", [](const H5::Group& root) {
    std::vector<SeriesColumn> out;
    for (hsize_t k = 0; k < root.getNumObjs(); ++k) {
      const std::string name = root.getObjnameByIdx(k);
      if (root.childObjType(name) != H5O_TYPE_DATASET) continue;
      const H5::DataSet ds = root.openDataSet(name);
      if (ds.getDataType().getClass() != H5T_FLOAT || ds.getSpace().getSimpleExtentNdims() != 1)
        continue;
      SeriesColumn c;
      c.name = name;
      if (ds.attrExists("units")) c.unit = read_attr_string(ds, "units");
      if (ds.attrExists("description")) c.description = read_attr_string(ds, "description");
      c.values = read_array<double>(root, name, 0);
      out.push_back(std::move(c));
    }
    return out;
  });
}

}  // namespace gransweep
