// Particle snapshots: the HDF5 arrays of one snapshot, its XDMF 3 sidecar, and the XDMF
// temporal collection over several (gransweep/snapshot_file.hpp).
#include "gransweep/snapshot_file.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "gransweep/summary.hpp"  // write_file_atomically, for the .xmf text
#include "h5_helpers.hpp"

namespace gransweep {

using namespace hdf5;  // the HDF5 wrappers are this file's vocabulary

namespace {

namespace fs = std::filesystem;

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
