// The warnings of summary.json ($.warnings) each start with the field they concern;
// dem-run writes them (core/src/shear_series.cpp) and dem-sweep status picks them out by
// these.
#pragma once

namespace gransweep {

inline constexpr char kWindowWarning[] = "steady_window: ";  // window before steady state
inline constexpr char kSemWarning[] = "_sem: ";              // after mu_s, mu_e, ...: no plateau

}  // namespace gransweep
