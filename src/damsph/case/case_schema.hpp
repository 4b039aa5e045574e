// Every key a case file may hold, by section: the one list the case reader
// (case_reader.cpp) and the [sweep] reader (solver/sweep.cpp) check their
// reads against, and that tests/unit/test_case_file.cpp checks
// docs/case-file.md against.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace damsph {

struct SchemaSection {
  // Dotted table path without array indices: "" is the top level,
  // "obstacle" every [[obstacle]] block, "physics.viscosity" the
  // viscosity table. "sweep.KEY" is an axis of [sweep] written as a table.
  std::string_view name;
  std::vector<std::string_view> keys;
  // The table also takes any key that `--set` accepts (a [sweep] axis, an
  // override of the reference or quick runs), beside `keys`.
  bool any_set_key = false;

  bool allows(std::string_view key) const { return std::find(keys.begin(), keys.end(), key) != keys.end(); }
};

// Some keys are accepted only in some cases (a box obstacle reads no
// `radius`, a 2D gauge no `y`); the reader still reports those as unknown.
// This is the union: no section reads a key missing here.
inline const std::vector<SchemaSection>& case_schema() {
  static const std::vector<SchemaSection> schema = {
      {"",
       {"case", "tank", "fluid", "obstacle", "wet_bed", "particles", "boundary", "physics", "time", "output", "gauge",
        "health", "probe", "sensor", "sweep"}},
      {"case", {"name", "description", "dimension"}},
      {"tank", {"min", "max", "open"}},
      {"fluid", {"min", "max"}},
      {"obstacle", {"name",   "shape",   "min",    "max",         "vertices",  "center",  "radius",   "axis",
                    "length", "base",    "file",   "scale",       "translate", "z_range", "rotation", "pivot",
                    "array",  "offsets", "motion", "motion_axis", "floating",  "density", "mass"}},
      {"obstacle.array", {"count", "spacing", "angle"}},
      {"wet_bed", {"depth"}},
      {"particles", {"dx", "lattice", "h_over_dx", "fill"}},
      {"boundary",
       {"model", "layers", "layout", "slip", "ghost_transition", "spacing_ratio", "cutoff_ratio", "strength",
        "depth_coefficient", "impact_coefficient"}},
      {"physics",
       {"rho0", "gravity", "gamma", "c0", "c0_coefficient", "xsph", "kernel", "viscosity", "density_diffusion",
        "density_filter", "kernel_correction", "shifting", "tensile_correction"}},
      {"physics.viscosity", {"model", "alpha", "nu0", "cs", "ci", "eta"}},
      {"physics.density_diffusion", {"model", "delta"}},
      {"physics.density_filter", {"model", "every"}},
      {"physics.shifting",
       {"model", "scaling", "coefficient", "anticlump", "exponent", "surface_ratio", "splash_ratio", "max_shift",
        "correct_fields"}},
      {"physics.tensile_correction", {"model", "epsilon", "epsilon_positive", "exponent"}},
      {"time", {"end", "cfl", "integrator", "verlet_euler_every", "max_steps"}},
      {"output",
       {"frame_interval", "series_interval", "frames", "force_interval", "probe_interval", "force_lowpass_hz",
        "checkpoint_interval", "checkpoint_wall", "gauge_interval", "profile_times", "profile_spacing", "profile_y",
        "sensor_interval", "sensor_lowpass_hz"}},
      {"gauge", {"name", "x", "y"}},
      {"probe", {"name", "at"}},
      {"sensor", {"name", "at", "normal", "diameter"}},
      {"health", {"rho_min_ratio", "rho_max_ratio", "max_lost_fraction", "density_out", "max_energy_gain"}},
      {"sweep", {"reference", "quick", "report"}, true},
      {"sweep.KEY", {"values", "label", "unit", "scale"}},
      {"sweep.reference", {"across"}, true},
      {"sweep.report", {"rows", "columns", "force", "smooth", "study", "study_rows", "study_columns"}},
      {"sweep.quick", {}, true},
  };
  return schema;
}

// The section named NAME, or nullptr.
inline const SchemaSection* schema_section(std::string_view name) {
  for (const auto& s : case_schema())
    if (s.name == name) return &s;
  return nullptr;
}

// The keys of section NAME as strings (empty for an unknown section).
inline std::vector<std::string> schema_keys(std::string_view name) {
  std::vector<std::string> out;
  if (const auto* s = schema_section(name))
    for (auto k : s->keys) out.emplace_back(k);
  return out;
}

// "obstacle[2].array" -> "obstacle.array": the schema name of a key path.
inline std::string schema_name(std::string_view path) {
  std::string out;
  bool in_index = false;
  for (const char ch : path) {
    if (ch == '[')
      in_index = true;
    else if (ch == ']')
      in_index = false;
    else if (!in_index)
      out += ch;
  }
  return out;
}

}  // namespace damsph
