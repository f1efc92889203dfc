// Series files (HDF5): a run's time series, one dataset per column, with its units.
//
// Errors as in state_file.hpp: HDF5 failures as std::runtime_error naming the file,
// invalid arguments as std::invalid_argument; call from one thread at a time.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gransweep {

// Series file: one 1-D double dataset per column at the root, named by `name`, with
// string attributes `units` and `description`. Root attributes come from a JSON object:
// strings as strings, integers as int64/uint64, other numbers as doubles, booleans as
// uint8, anything else as its JSON text.
struct SeriesColumn {
  std::string name, unit, description;
  std::vector<double> values;
};

void write_series(const std::string& path, const std::vector<SeriesColumn>& columns,
                  const nlohmann::json& attributes);

// The columns of a series file (its 1-D double datasets, in name order, with their units
// and descriptions; other objects are skipped). Follows a symlink at `path`: a caller that
// must not checks the file first (dem-sweep serve reads run directories that way).
std::vector<SeriesColumn> read_series(const std::string& path);

}  // namespace gransweep
