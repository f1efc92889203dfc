// Particle snapshots: the HDF5 arrays of one snapshot, its XDMF 3 sidecar, and the XDMF
// temporal collection over several (gransweep/snapshot_file.hpp).
#include "gransweep/snapshot_file.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

#include "gransweep/atomic_file.hpp"  // for the .xmf text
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

// What a snapshot's .h5 root attributes say: the grid's size, its place on the time
// axis and its cell.
struct GridInfo {
  std::size_t n = 0;
  double strain = 0, travelled_strain = 0, time = 0;
  std::uint64_t step = 0;
  Box box;
  bool has_box = true;  // false for a snapshot of an earlier format (below)
};

// The root attributes' names, as the .h5, the collection's <Information> and the single
// file's comment spell them.
constexpr const char* kStrain = "strain";
constexpr const char* kTravelledStrain = "travelled_strain";
constexpr const char* kTime = "time";
constexpr const char* kStep = "step";
constexpr const char* kBoxSize = "box_size_m";
constexpr const char* kPeriodic = "periodic";

// The root attributes as (name, exact text), in the order they are documented.
std::vector<std::pair<const char*, std::string>> attribute_texts(const GridInfo& g) {
  const auto flag = [&](int k) { return std::string(g.box.periodic[k] ? "1" : "0"); };
  std::vector<std::pair<const char*, std::string>> out = {
      {kTravelledStrain, exact(g.travelled_strain)},
      {kStrain, exact(g.strain)},
      {kTime, exact(g.time)},
      {kStep, std::to_string(g.step)}};
  if (!g.has_box) return out;
  out.emplace_back(kBoxSize,
                   exact(g.box.size[0]) + " " + exact(g.box.size[1]) + " " + exact(g.box.size[2]));
  out.emplace_back(kPeriodic, flag(0) + " " + flag(1) + " " + flag(2));
  return out;
}

// The root attributes as <Information> elements. Inside a temporal collection only:
// meshio.read refuses them in a single grid.
std::string information(const GridInfo& g, const std::string& indent) {
  std::string x;
  for (const auto& [name, value] : attribute_texts(g))
    x += indent + "<Information Name=\"" + name + "\" Value=\"" + value + "\"/>\n";
  return x;
}

// The root attributes as an XML comment, for a reader of a single file's text (XML
// parsers skip comments). Numbers only, so no "--" can end it early.
std::string comment(const GridInfo& g) {
  std::string x = "<!-- gransweep snapshot; root attributes of the .h5:";
  for (const auto& [name, value] : attribute_texts(g))
    x += std::string(" ") + name + " " + value + ";";
  return x + " times in s, lengths in m, periodic x y z -->\n";
}

// One Uniform grid of g.n points whose arrays live in h5_ref (a path relative to the
// .xmf); in a collection (timed) it carries its <Time> and <Information>. The
// connectivity is explicit (/point_ids): the Xdmf3 reader builds its cells from the
// topology's values and would otherwise make none. The positions are also a point
// array, since meshio's time-series reader takes the points of the first grid only.
std::string snapshot_grid(const std::string& name, const std::string& h5_ref, const GridInfo& g,
                          bool timed, const std::string& indent) {
  const std::string N = std::to_string(g.n), ref = xml_escape(h5_ref);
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
  if (timed) {
    x += indent + "  <Time Value=\"" + exact(g.travelled_strain) + "\"/>\n";
    x += information(g, indent + "  ");
  }
  x += indent + "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + N +
       "\" NodesPerElement=\"1\">\n" + indent + "    " + item(N, "Int", 4, "point_ids") + "\n" +
       indent + "  </Topology>\n";
  x += indent + "  <Geometry GeometryType=\"XYZ\">\n" + indent + "    " +
       item(N + " 3", "Float", 8, "positions") + "\n" + indent + "  </Geometry>\n";
  x += attribute("positions", "Vector", item(N + " 3", "Float", 8, "positions"));
  x += attribute("radius", "Scalar", item(N, "Float", 8, "radius"));
  x += attribute("sigma_max", "Scalar", item(N, "Float", 8, "sigma_max"));
  x += attribute("velocities", "Vector", item(N + " 3", "Float", 8, "velocities"));
  x += attribute("angular_velocities", "Vector", item(N + " 3", "Float", 8, "angular_velocities"));
  x += attribute("group", "Scalar", item(N, "UChar", 1, "group"));
  x += attribute("stress", "Tensor", item(N + " 9", "Float", 8, "stress"));
  x += indent + "</Grid>\n";
  return x;
}

std::string xdmf_document(const std::string& body, const std::string& header = "") {
  return "<?xml version=\"1.0\" ?>\n" + header + "<Xdmf Version=\"3.0\">\n  <Domain>\n" + body +
         "  </Domain>\n</Xdmf>\n";
}

std::string with_extension(const std::string& path, const char* ext) {
  return fs::path(path).replace_extension(ext).string();
}

GridInfo read_grid_info(const std::string& h5) {
  return read_h5<GridInfo>(h5, "snapshot", [](const H5::Group& root) {
    GridInfo g;
    g.n = dataset_rows(root, "positions");
    read_attr(root, kStrain, &g.strain);
    read_attr(root, kTime, &g.time);
    read_attr(root, kStep, &g.step);
    // A run begun by a binary before travelled_strain and the box were recorded, and
    // resumed by this one, has such snapshots: |strain| is their strain travelled (exact
    // for monotonic shear), and they carry no box. Anything else missing is an error.
    if (!root.attrExists(kTravelledStrain)) {
      g.travelled_strain = std::abs(g.strain);
      g.has_box = false;
      return g;
    }
    read_attr(root, kTravelledStrain, &g.travelled_strain);
    read_attr(root, kBoxSize, g.box.size.data(), 3);
    std::array<std::uint8_t, 3> periodic{};
    read_attr(root, kPeriodic, periodic.data(), 3);
    for (int k = 0; k < 3; ++k) g.box.periodic[k] = periodic[k] != 0;
    return g;
  });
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
    write_attr(root, kStrain, &s.strain);
    write_attr(root, kTravelledStrain, &s.travelled_strain);
    write_attr(root, kTime, &s.time);
    write_attr(root, kStep, &s.step);
    write_attr(root, kBoxSize, s.box.size.data(), 3);
    const std::array<std::uint8_t, 3> periodic{s.box.periodic[0], s.box.periodic[1],
                                               s.box.periodic[2]};
    write_attr(root, kPeriodic, periodic.data(), 3);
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

  const GridInfo g{n, s.strain, s.travelled_strain, s.time, s.step, s.box};
  const std::string h5_name = fs::path(h5_path).filename().string();
  write_file_atomically(
      xmf_path, xdmf_document(snapshot_grid("particles", h5_name, g, false, "    "), comment(g)));
}

void write_snapshot_collection(const std::string& xmf_path, const std::vector<std::string>& files) {
  H5::Exception::dontPrint();
  fs::path dir = fs::path(xmf_path).parent_path();
  if (dir.empty()) dir = ".";
  std::string grids;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string h5 = with_extension(files[k], ".h5");
    const std::string ref = fs::absolute(h5)
                                .lexically_normal()
                                .lexically_relative(fs::absolute(dir).lexically_normal())
                                .string();
    grids +=
        snapshot_grid("snapshot_" + std::to_string(k), ref, read_grid_info(h5), true, "      ");
  }
  write_file_atomically(xmf_path,
                        xdmf_document("    <Grid Name=\"snapshots\" GridType=\"Collection\" "
                                      "CollectionType=\"Temporal\">\n" +
                                      grids + "    </Grid>\n"));
}

}  // namespace gransweep
