// The energy modes are written once (energy_modes.hpp): the ledger's JSON blocks, the
// series columns and the summary schema follow that list.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gransweep/energy_modes.hpp"
#include "gransweep/shear_series.hpp"
#include "gransweep/summary.hpp"

namespace gransweep {
namespace {

using Json = nlohmann::json;

std::vector<std::string> mode_names() {
  std::vector<std::string> out;
  for (const EnergyMode& m : kEnergyModes) out.emplace_back(m.name);
  return out;
}

TEST(EnergyModes, ModesOfIndexesTheNamedMembersInTableOrder) {
  ModeEnergies e;
  for (std::size_t k = 0; k < kModeCount; ++k) e[k] = static_cast<double>(k + 1);
  EXPECT_EQ(e.normal, 1.0);
  EXPECT_EQ(e.twisting, static_cast<double>(kModeCount));
  EXPECT_EQ(e.total(), kModeCount * (kModeCount + 1) / 2.0);
  EXPECT_EQ((e - e).total(), 0.0);
}

TEST(EnergyModes, SummaryBlocksHoldEveryModeByName) {
  EnergyLedger l;
  for (std::size_t k = 0; k < kModeCount; ++k) l.stored[k] = 0.5 + static_cast<double>(k);
  const Json e = energy_json(l);
  for (const char* block : {"stored", "contact_work", "dissipated"}) {
    SCOPED_TRACE(block);
    std::vector<std::string> keys;
    for (const auto& [key, value] : e.at(block).items()) keys.push_back(key);
    std::vector<std::string> names = mode_names();
    std::sort(names.begin(), names.end());  // nlohmann's objects are sorted
    EXPECT_EQ(keys, names);
  }
  EXPECT_EQ(e["stored"]["rolling"], 2.5);
}

TEST(EnergyModes, SeriesHasStoredAndDissipatedColumnsPerMode) {
  std::vector<std::string> columns;
  for (const SeriesColumn& c : ShearSeries().columns()) columns.push_back(c.name);
  std::size_t at = 0;
  for (const char* prefix : {"stored_", "dissipated_"}) {
    for (const std::string& mode : mode_names()) {
      const auto it = std::find(columns.begin(), columns.end(), prefix + mode);
      ASSERT_NE(it, columns.end()) << prefix << mode;
      const auto index = static_cast<std::size_t>(it - columns.begin());
      EXPECT_GT(index, at) << "per-mode columns are in table order";
      at = index;
    }
  }
}

// summary.schema.json is a file users validate against; its per-mode objects must list
// the modes of energy_modes.hpp, in that order.
TEST(EnergyModes, SummarySchemaListsTheModes) {
  std::ifstream in(std::string(GRANSWEEP_SOURCE_DIR) + "/schemas/summary.schema.json");
  const Json schema = Json::parse(in);
  const Json names = mode_names();
  EXPECT_EQ(schema["definitions"]["modes"]["required"], names);
  for (const char* key : {"energy_fraction", "energy_fraction_eq20", "energy_fraction_eq20_22"}) {
    SCOPED_TRACE(key);
    EXPECT_EQ(schema["properties"][key]["required"], names);
  }
}

}  // namespace
}  // namespace gransweep
