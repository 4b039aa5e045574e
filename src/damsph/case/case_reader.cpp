// TOML case reader: overrides, type and range checks with file/line/key in
// every error, unknown-key detection (every key read is one case_schema()
// lists), one function per section, and derived quantities.
#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "damsph/case/case_config.hpp"
#include "damsph/case/case_schema.hpp"
#include "damsph/case/lattice.hpp"
#include "damsph/geometry/stl.hpp"

namespace damsph {

const char* name_of(Lattice v) { return v == Lattice::Cartesian ? "cartesian" : "staggered"; }
const char* name_of(FillRule v) { return v == FillRule::Exact ? "exact" : "nearest"; }
const char* name_of(DensityOut v) { return v == DensityOut::Stop ? "stop" : "remove"; }
const char* name_of(IntegratorKind v) {
  switch (v) {
    case IntegratorKind::PredictorCorrector: return "predictor_corrector";
    case IntegratorKind::Symplectic: return "symplectic";
    case IntegratorKind::Verlet: return "verlet";
    case IntegratorKind::Beeman: return "beeman";
  }
  return "?";
}
const char* name_of(KernelKind v) {
  switch (v) {
    case KernelKind::Wendland: return "wendland";
    case KernelKind::CubicSpline: return "cubic_spline";
    case KernelKind::Quadratic: return "quadratic";
    case KernelKind::Gaussian: return "gaussian";
  }
  return "?";
}
const char* name_of(ViscosityKind v) {
  switch (v) {
    case ViscosityKind::Artificial: return "artificial";
    case ViscosityKind::Laminar: return "laminar";
    case ViscosityKind::LaminarSps: return "laminar_sps";
    case ViscosityKind::Riemann: return "riemann";
  }
  return "?";
}
const char* name_of(DiffusionKind v) {
  switch (v) {
    case DiffusionKind::None: return "none";
    case DiffusionKind::MolteniColagrossi: return "molteni_colagrossi";
    case DiffusionKind::Fourtakas: return "fourtakas";
  }
  return "?";
}
const char* name_of(BoundaryKind v) {
  switch (v) {
    case BoundaryKind::Dynamic: return "dynamic";
    case BoundaryKind::Mdbc: return "mdbc";
    case BoundaryKind::Repulsive: return "repulsive";
  }
  return "?";
}
const char* name_of(WallLayout v) { return v == WallLayout::Staggered ? "staggered" : "cartesian"; }
const char* name_of(WallSlip v) { return v == WallSlip::NoSlip ? "no_slip" : "free_slip"; }
const char* name_of(GhostTransition v) { return v == GhostTransition::Smooth ? "smooth" : "step"; }
const char* name_of(TensileKind v) {
  switch (v) {
    case TensileKind::None: return "none";
    case TensileKind::Monaghan: return "monaghan";
  }
  return "?";
}

const char* name_of(ShiftingKind v) {
  switch (v) {
    case ShiftingKind::None: return "none";
    case ShiftingKind::Fickian: return "fickian";
  }
  return "?";
}
const char* name_of(ShiftScaling v) {
  switch (v) {
    case ShiftScaling::Velocity: return "velocity";
    case ShiftScaling::Fixed: return "fixed";
  }
  return "?";
}
const char* name_of(FilterModel v) {
  switch (v) {
    case FilterModel::None: return "none";
    case FilterModel::Shepard: return "shepard";
    case FilterModel::Mls: return "mls";
  }
  return "?";
}

namespace {

// Every value of an option enum, for choice().
template <class E>
std::vector<std::pair<std::string, E>> choices(std::initializer_list<E> all) {
  std::vector<std::pair<std::string, E>> out;
  for (E e : all) out.emplace_back(name_of(e), e);
  return out;
}

std::string source_file(const toml::node& n, const std::string& fallback) {
  const auto& p = n.source().path;
  return p ? std::string(*p) : fallback;
}
int source_line(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// Levenshtein distance, for "did you mean" on a misspelt key.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" for the closest name within 2 edits (a third of a
// long word), else ""; of names equally close, the first in alphabetical order.
template <class Names>
std::string did_you_mean(const std::string& key, const Names& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const auto& n : names) {
    const std::size_t d = edit_distance(key, n);
    if (d < best_d || (d == best_d && !best.empty() && std::string_view(n) < best)) best_d = d, best = n;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

// One TOML table being read: remembers which keys were used so that the
// rest can be reported as unknown.
using OverrideMap = std::map<std::string, std::string>;  // key path -> "--set key=value"

class Section {
 public:
  Section(const toml::table& t, std::string prefix, std::string file, std::shared_ptr<const OverrideMap> overrides)
      : t_(t),
        prefix_(std::move(prefix)),
        file_(std::move(file)),
        overrides_(std::move(overrides)),
        schema_(schema_section(schema_name(prefix_))) {
    if (!schema_) throw std::logic_error("case_schema() has no section '" + schema_name(prefix_) + "'");
  }

  std::string key_path(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }

  [[noreturn]] void fail(const std::string& k, const std::string& what) const {
    // A missing key may be a misspelt one: the unknown key is the real error.
    if (what.rfind("required key is missing", 0) == 0)
      for (const auto& [key, n] : t_)
        if (!used_.count(std::string(key.str())) && edit_distance(std::string(key.str()), k) <= 2)
          unknown(std::string(key.str()), n, key.source().begin.line, std::vector<std::string>{k});
    // Values given on the command line are reported as such.
    for (const auto& [path, spec] : *overrides_)
      if (path == key_path(k) || key_path(k).rfind(path + ".", 0) == 0) throw CaseError(spec, 0, key_path(k), what);
    if (const toml::node* n = t_.get(k)) throw CaseError(source_file(*n, file_), source_line(*n), key_path(k), what);
    throw CaseError(source_file(t_, file_), source_line(t_), key_path(k), what);
  }
  [[noreturn]] void fail_section(const std::string& what) const {
    throw CaseError(source_file(t_, file_), source_line(t_), prefix_, what);
  }

  const toml::node* node(const std::string& k) {
    declared(k);
    used_.insert(k);
    return t_.get(k);
  }
  bool has(const std::string& k) const {
    declared(k);
    return t_.contains(k);
  }

  Real real(const std::string& k, std::optional<Real> def, Real lo, Real hi, bool lo_open = false) {
    const toml::node* n = node(k);
    if (!n) {
      if (!def) fail(k, "required key is missing");
      return *def;
    }
    Real v;
    if (auto f = n->as_floating_point())
      v = f->get();
    else if (auto i = n->as_integer())
      v = static_cast<Real>(i->get());
    else
      fail(k, fmt::format("expected a number, got {}", type_name(*n)));
    check_range(k, v, lo, hi, lo_open);
    return v;
  }

  long integer(const std::string& k, long def, long lo, long hi) {
    const toml::node* n = node(k);
    if (!n) return def;
    auto i = n->as_integer();
    if (!i) fail(k, fmt::format("expected an integer, got {}", type_name(*n)));
    const long v = static_cast<long>(i->get());
    if (v < lo || v > hi) fail(k, fmt::format("value {} is out of range [{}, {}]", v, lo, hi));
    return v;
  }

  bool boolean(const std::string& k, bool def) {
    const toml::node* n = node(k);
    if (!n) return def;
    auto b = n->as_boolean();
    if (!b) fail(k, fmt::format("expected true or false, got {}", type_name(*n)));
    return b->get();
  }

  std::string string(const std::string& k, std::optional<std::string> def) {
    const toml::node* n = node(k);
    if (!n) {
      if (!def) fail(k, "required key is missing");
      return *def;
    }
    auto s = n->as_string();
    if (!s) fail(k, fmt::format("expected a string, got {}", type_name(*n)));
    return s->get();
  }

  template <class E>
  E choice(const std::string& k, E def, const std::vector<std::pair<std::string, E>>& options) {
    if (!has(k)) {
      node(k);
      return def;
    }
    const std::string s = string(k, std::nullopt);
    for (const auto& [name, e] : options)
      if (name == s) return e;
    std::string list;
    for (const auto& o : options) list += (list.empty() ? "\"" : ", \"") + o.first + "\"";
    fail(k, fmt::format("unknown choice \"{}\"; expected one of {}", s, list));
  }

  std::array<Real, 3> vec(const std::string& k, int dim) {
    const toml::node* n = node(k);
    if (!n) fail(k, "required key is missing");
    auto a = n->as_array();
    if (!a) fail(k, fmt::format("expected an array of {} numbers, got {}", dim, type_name(*n)));
    if (static_cast<int>(a->size()) != dim)
      fail(k, fmt::format("expected {} numbers (the case is {}D), got {}", dim, dim, a->size()));
    std::array<Real, 3> v{};
    for (int d = 0; d < dim; ++d) {
      const toml::node& e = component(*a, d);
      if (auto f = e.as_floating_point())
        component(v, d) = f->get();
      else if (auto i = e.as_integer())
        component(v, d) = static_cast<Real>(i->get());
      else
        fail(k, fmt::format("entry {} is {}, expected a number", d, type_name(e)));
      if (!std::isfinite(component(v, d))) fail(k, "entries must be finite");
    }
    return v;
  }

  // The [[k]] blocks (none when absent), each a section named k[i].
  std::vector<Section> blocks(const std::string& k) {
    const toml::node* n = node(k);
    if (!n) return {};
    auto arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) fail(k, fmt::format("expected one or more [[{}]] blocks", k));
    std::vector<Section> out;
    for (std::size_t i = 0; i < arr->size(); ++i)
      out.emplace_back(*arr->get(i)->as_table(), fmt::format("{}[{}]", key_path(k), i), file_, overrides_);
    return out;
  }
  // The same table with no key read yet (an array copy reads its block again).
  Section again() const { return Section(t_, prefix_, file_, overrides_); }

  std::optional<Section> sub(const std::string& k) {
    const toml::node* n = node(k);
    if (!n) return std::nullopt;
    auto t = n->as_table();
    if (!t) fail(k, fmt::format("expected a table, got {}", type_name(*n)));
    return Section(*t, key_path(k), file_, overrides_);
  }

  // Reports a key outside the schema before anything else is checked, so a
  // misspelt section is named as such rather than as a missing one.
  void allow_only() const {
    for (const auto& [k, n] : t_)
      if (!schema_->allows(k.str())) unknown(std::string(k.str()), n, k.source().begin.line, schema_->keys);
  }

  // Every key not read is a mistake (usually a typo): report the first.
  void finish() const {
    for (const auto& [k, n] : t_) {
      const std::string key(k.str());
      if (!used_.count(key)) unknown(key, n, k.source().begin.line, used_);
    }
  }

  const toml::table& table() const { return t_; }
  const std::string& file() const { return file_; }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date/time";
    }
  }

 private:
  void check_range(const std::string& k, Real v, Real lo, Real hi, bool lo_open) {
    if (!std::isfinite(v)) fail(k, "value must be finite");
    if (v < lo || v > hi || (lo_open && v == lo))
      fail(k, fmt::format("value {} is out of range {}{}, {}]", v, lo_open ? "(" : "[", lo, hi));
  }

  // Every key the reader asks for is in case_schema(), which the docs are checked against.
  void declared(const std::string& k) const {
    if (!schema_->allows(k))
      throw std::logic_error(fmt::format("the case reader reads '{}', which case_schema() does not list for '{}'",
                                         key_path(k), schema_->name));
  }

  template <class Names>
  [[noreturn]] void unknown(const std::string& key, const toml::node& n, toml::source_index line,
                            const Names& allowed) const {
    throw CaseError(
        source_file(n, file_), static_cast<int>(line), key_path(key),
        "unknown key" + did_you_mean(key, allowed) + " (see docs/case-file.md for the keys of this section)");
  }

  const toml::table& t_;
  std::string prefix_;
  std::string file_;
  std::shared_ptr<const OverrideMap> overrides_;
  const SchemaSection* schema_;
  std::set<std::string> used_;
};

// "a.b[2].c" -> {"a", "b", "[2]", "c"}
std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (std::size_t i = 0; i < key.size(); ++i) {
    const char ch = key[i];
    if (ch == '.') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else if (ch == '[') {
      if (!cur.empty()) parts.push_back(cur);
      cur = "[";
    } else if (ch == ']') {
      parts.push_back(cur + "]");
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

void apply_override(toml::table& root, const std::string& spec) {
  const auto eq = spec.find('=');
  const std::string where = "--set " + spec;
  if (eq == std::string::npos || eq == 0)
    throw CaseError("--set", 0, spec, "expected key=value, e.g. particles.dx=0.005");
  std::string key = spec.substr(0, eq);
  std::string value = spec.substr(eq + 1);
  key.erase(key.find_last_not_of(" \t") + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, where);
  } catch (const toml::parse_error&) {
    // Bare words are taken as strings, so --set physics.kernel=wendland works.
    try {
      parsed = toml::parse("v = \"" + value + "\"", where);
    } catch (const toml::parse_error& e) {
      throw CaseError(where, 0, key, fmt::format("cannot parse value '{}'", value));
    }
  }
  const auto parts = split_key(key);
  if (parts.empty()) throw CaseError(where, 0, key, "empty key");
  toml::node* cur = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (p.front() == '[') {
      auto* arr = cur->as_array();
      const std::string digits = p.substr(1, p.size() - 2);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        throw CaseError(where, 0, key, fmt::format("index {} is not a whole number", p));
      const auto idx = static_cast<std::size_t>(std::stoul(digits));
      if (!arr || idx >= arr->size()) throw CaseError(where, 0, key, fmt::format("no element {} to override", p));
      cur = arr->get(idx);
    } else {
      auto* tbl = cur->as_table();
      if (!tbl) throw CaseError(where, 0, key, fmt::format("cannot descend into '{}': its parent is not a table", p));
      if (!tbl->contains(p)) tbl->insert(p, toml::table{});
      cur = tbl->get(p);
    }
  }
  auto* tbl = cur->as_table();
  const std::string& last = parts.back();
  if (!tbl || last.front() == '[') throw CaseError(where, 0, key, "the key must end in a table entry");
  tbl->insert_or_assign(last, *parsed.get("v"));
}

// The copies of an [[obstacle]] block: `array = { count, spacing, angle }`
// (a line through the base placement, `angle` degrees clockwise from +x in
// the horizontal plane, as the study's arrangement angle) or `offsets`, a
// list of translations. Copies are named <name>_1, <name>_2, ...
std::vector<std::array<Real, 3>> read_copies(Section& os, int dim) {
  std::vector<std::array<Real, 3>> shifts;
  if (os.has("array") && os.has("offsets")) os.fail("offsets", "give either array or offsets, not both");
  if (auto as = os.sub("array")) {
    const long count = as->integer("count", 0, 1, 10000);
    if (count == 0) as->fail("count", "required key is missing");
    const Real spacing = as->real("spacing", std::nullopt, 0, 1e6, true);
    const Real angle = as->real("angle", 0.0, -360, 360);
    if (dim == 2 && angle != 0) as->fail("angle", "a 2D array runs along x: angle must be 0");
    const Real a = angle * pi / 180;
    for (long k = 0; k < count; ++k) {
      std::array<Real, 3> s{};
      s[0] = static_cast<Real>(k) * spacing * std::cos(a);
      if (dim == 3) s[1] = -static_cast<Real>(k) * spacing * std::sin(a);  // clockwise seen from above
      shifts.push_back(s);
    }
    as->finish();
  } else if (const toml::node* n = os.node("offsets")) {
    auto arr = n->as_array();
    if (!arr || arr->empty()) os.fail("offsets", "expected a non-empty array of translations");
    for (const auto& e : *arr) {
      auto p = e.as_array();
      if (!p || static_cast<int>(p->size()) != dim) os.fail("offsets", fmt::format("every offset has {} numbers", dim));
      std::array<Real, 3> s{};
      for (int d = 0; d < dim; ++d) {
        const toml::node& x = component(*p, d);
        if (auto f = x.as_floating_point())
          component(s, d) = f->get();
        else if (auto iv = x.as_integer())
          component(s, d) = static_cast<Real>(iv->get());
        else
          os.fail("offsets", "every offset is an array of numbers");
      }
      shifts.push_back(s);
    }
  }
  return shifts;
}

// Meshes already read, by file and placement: array copies share one.
using MeshCache = std::map<std::string, std::shared_ptr<const TriangleMesh>>;

// KEY as a unit vector (3 numbers, not all zero).
std::array<Real, 3> unit_vector(Section& os, const std::string& key) {
  auto a = os.vec(key, 3);
  const Real n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(n > 0)) os.fail(key, "the axis must not be the zero vector");
  for (auto& e : a) e /= n;
  return a;
}

// A simple polygon of at least 3 [a, b] vertices: a 2D polygon's [x, z], a prism's [x, y].
void read_vertices(Section& os, const std::string& key, ObstacleConfig& o) {
  const toml::node* n = os.node(key);
  auto a = n ? n->as_array() : nullptr;
  if (!a) os.fail(key, "expected an array of [x, z] pairs (2D) or [x, y] pairs (prism)");
  for (const auto& e : *a) {
    auto p = e.as_array();
    if (!p || p->size() != 2) os.fail(key, "every vertex is a pair of numbers");
    std::array<Real, 2> v{};
    for (std::size_t k = 0; k < 2; ++k) {
      const toml::node& x = *p->get(k);
      if (auto f = x.as_floating_point())
        v[k] = f->get();
      else if (auto iv = x.as_integer())
        v[k] = static_cast<Real>(iv->get());
      else
        os.fail(key, "every vertex is a pair of numbers");
    }
    o.vertices.push_back(v);
  }
  if (o.vertices.size() < 3) os.fail(key, "a polygon needs at least 3 vertices");
  if (polygon_self_intersects(o.vertices)) os.fail(key, "the polygon intersects itself");
  if (std::abs(polygon_area2(o.vertices)) < 1e-14) os.fail(key, "the polygon has no area");
}

// One reader per shape: the shape's own keys into `o`.
void read_box(Section& os, int dim, ObstacleConfig& o) {
  o.shape = ShapeKind::Box;
  o.lo = os.vec("min", dim);
  o.hi = os.vec("max", dim);
  for (int d = 0; d < dim; ++d)
    if (component(o.hi, d) <= component(o.lo, d)) os.fail("max", "every entry must exceed min");
}

void read_polygon(Section& os, ObstacleConfig& o) {
  o.shape = ShapeKind::Polygon;
  read_vertices(os, "vertices", o);
}

void read_sphere(Section& os, ObstacleConfig& o) {
  o.shape = ShapeKind::Sphere;
  o.center = os.vec("center", 3);
  o.radius = os.real("radius", std::nullopt, 0, 1e6, true);
}

// A vertical column over the tank's height (a 2-number center), or a
// cylinder of a given length along any axis (a 3-number center, or a base).
void read_cylinder(Section& os, const Box& tank, ObstacleConfig& o) {
  o.shape = ShapeKind::Cylinder;
  o.radius = os.real("radius", std::nullopt, 0, 1e6, true);
  const toml::node* cn = os.node("center");
  const bool vertical_full = cn && cn->as_array() && cn->as_array()->size() == 2 && !os.has("base");
  if (vertical_full) {
    // The study's columns: vertical, over the tank's whole height.
    if (os.has("axis"))
      os.fail("axis",
              "a cylinder with a 2-number center is vertical; give a 3-number center (or base) and a "
              "length to set its axis");
    if (os.has("length"))
      os.fail("length",
              "a cylinder with a 2-number center spans the tank's height; give a 3-number center (or "
              "base) for a length");
    const auto cxy = os.vec("center", 2);
    o.center = {cxy[0], cxy[1], 0};
    o.lo[2] = tank.lo[2];
    o.hi[2] = tank.hi[2];
    return;
  }
  if (os.has("center") == os.has("base"))
    os.fail("center",
            "give the cylinder's center ([x, y] for a vertical one over the tank's height, [x, y, z] "
            "for its middle) or its base, not both");
  o.axis = os.has("axis") ? unit_vector(os, "axis") : std::array<Real, 3>{0, 0, 1};
  o.length = os.real("length", std::nullopt, 0, 1e6, true);
  if (os.has("base")) {
    const auto b = os.vec("base", 3);
    for (std::size_t d = 0; d < 3; ++d) o.center[d] = b[d] + 0.5 * o.length * o.axis[d];
  } else {
    o.center = os.vec("center", 3);
  }
}

// A triangle mesh from an STL file (relative to the case file), scaled and
// translated; read once per file and placement.
void read_stl_shape(Section& os, ObstacleConfig& o, MeshCache& meshes) {
  o.shape = ShapeKind::Mesh;
  const std::string rel = os.string("file", std::nullopt);
  namespace fs = std::filesystem;
  fs::path fp(rel);
  if (fp.is_relative()) fp = fs::path(os.file()).parent_path() / fp;
  o.file = fs::absolute(fp).lexically_normal().string();
  if (const toml::node* n = os.node("scale")) {
    if (n->is_number()) {
      const Real k = os.real("scale", 1.0, 0, 1e6, true);
      o.scale = {k, k, k};
    } else {
      o.scale = os.vec("scale", 3);
      for (Real k : o.scale)
        if (!(k > 0)) os.fail("scale", "every factor must be positive");
    }
  }
  if (os.has("translate")) o.translate = os.vec("translate", 3);
  const std::string key = fmt::format("{}|{}|{}|{}|{}|{}|{}", o.file, o.scale[0], o.scale[1], o.scale[2],
                                      o.translate[0], o.translate[1], o.translate[2]);
  if (auto it = meshes.find(key); it != meshes.end()) {
    o.mesh = it->second;
    return;
  }
  try {
    auto stl = read_stl(o.file);
    for (auto& t : stl.triangles)
      for (auto& v : t)
        for (int d = 0; d < 3; ++d) v[d] = component(o.scale, d) * v[d] + component(o.translate, d);
    try {
      o.mesh = std::make_shared<const TriangleMesh>(stl.triangles);
    } catch (const MeshError& e) {
      throw MeshError(fmt::format("'{}': {}", o.file, e.what()));
    }
    meshes[key] = o.mesh;
  } catch (const MeshError& e) {
    os.fail("file", fmt::format("obstacle '{}': {}", o.name, e.what()));
  }
}

void read_prism(Section& os, ObstacleConfig& o) {
  o.shape = ShapeKind::Prism;
  read_vertices(os, "vertices", o);
  const auto zr = os.vec("z_range", 2);
  if (zr[1] <= zr[0]) os.fail("z_range", "the second entry must exceed the first");
  o.lo[2] = zr[0];
  o.hi[2] = zr[1];
}

// A prescribed motion: [[t, dx, dz], ...] (2D) or [[t, dx, dy, dz], ...]
// (3D), times increasing, each row optionally ending in an angle (degrees)
// about motion_axis (3D).
void read_motion(Section& os, int dim, ObstacleConfig& o) {
  if (const toml::node* n = os.node("motion")) {
    auto arr = n->as_array();
    if (!arr || arr->size() < 2) os.fail("motion", "expected at least two rows [t, displacement...]");
    const auto* first = arr->get(0)->as_array();
    o.motion_rotates = first && static_cast<int>(first->size()) == dim + 2;
    const int columns = dim + 1 + (o.motion_rotates ? 1 : 0);
    for (const auto& e : *arr) {
      auto row = e.as_array();
      if (!row || static_cast<int>(row->size()) != columns)
        os.fail("motion", fmt::format("every row is [t, {} displacement components] (s, m) or, in every row, "
                                      "[t, {} displacement components, angle] (s, m, degrees)",
                                      dim, dim));
      std::array<Real, 5> r{};
      for (std::size_t k = 0; k < row->size(); ++k) {
        const toml::node& x = *row->get(k);
        if (auto f = x.as_floating_point())
          r[k] = f->get();
        else if (auto iv = x.as_integer())
          r[k] = static_cast<Real>(iv->get());
        else
          os.fail("motion", "rows hold numbers only");
      }
      if (!o.motion.empty() && r[0] <= o.motion.back()[0]) os.fail("motion", "times must increase from row to row");
      o.motion.push_back(r);
    }
  }
  if (os.has("motion_axis")) {
    if (dim == 2) os.fail("motion_axis", "a 2D obstacle turns in the x-z plane: motion_axis is for 3D cases");
    if (!o.motion_rotates) os.fail("motion_axis", "needs an angle column in every motion row");
    o.motion_axis = unit_vector(os, "motion_axis");
  }
}

// A floating body: exactly one of density and mass, and no motion table.
void read_floating(Section& os, ObstacleConfig& o) {
  o.floating = os.boolean("floating", false);
  if (o.floating) {
    if (!o.motion.empty()) os.fail("floating", "a floating obstacle moves with the flow: remove its motion table");
    if (os.has("density") == os.has("mass"))
      os.fail("floating", "a floating obstacle needs exactly one of density (kg/m^3) or mass (kg; 2D: kg/m)");
    o.density = os.real("density", 0.0, 0, 1e6, true);
    o.mass = os.real("mass", 0.0, 0, 1e9, true);
  } else if (os.has("density") || os.has("mass")) {
    os.fail(os.has("density") ? "density" : "mass", "only a floating obstacle (floating = true) has a mass");
  }
}

// Inside the tank: a bounding box of the placed shape, with a tolerance of
// 1e-9 of the tank.
template <int D>
void check_inside_tank(const Section& os, const Box& tank, const ObstacleConfig& o) {
  Vec<D> lo, hi;
  obstacle_bounds<D>(o, lo, hi);
  for (int d = 0; d < D; ++d) {
    const Real tol = 1e-9 * (component(tank.hi, d) - component(tank.lo, d)) + 1e-12;
    if (lo[d] < component(tank.lo, d) - tol || hi[d] > component(tank.hi, d) + tol)
      os.fail_section(fmt::format("obstacle '{}' reaches outside the tank", o.name));
  }
}

// One [[obstacle]] block (or one copy of it, shifted by `shift`): shape
// parameters, placement, motion, and the checks that need only the obstacle
// itself and the tank.
ObstacleConfig read_obstacle(Section& os, int dim, const Box& tank, const std::array<Real, 3>& shift,
                             MeshCache& meshes) {
  ObstacleConfig o;
  o.shift = shift;
  o.name = os.string("name", std::nullopt);
  o.line = source_line(os.table());
  if (o.name == "tank") os.fail("name", "\"tank\" names the tank's walls in forces.csv; choose another obstacle name");
  const std::string shape = os.string("shape", std::nullopt);
  const std::vector<std::string> allowed = dim == 2
                                               ? std::vector<std::string>{"box", "polygon"}
                                               : std::vector<std::string>{"box", "cylinder", "prism", "sphere", "stl"};
  if (std::find(allowed.begin(), allowed.end(), shape) == allowed.end())
    os.fail("shape",
            fmt::format("unknown shape \"{}\" for a {}D case; expected one of {}", shape, dim,
                        dim == 2 ? "\"box\", \"polygon\"" : "\"box\", \"cylinder\", \"prism\", \"sphere\", \"stl\""));
  if (shape == "box")
    read_box(os, dim, o);
  else if (shape == "polygon")
    read_polygon(os, o);
  else if (shape == "sphere")
    read_sphere(os, o);
  else if (shape == "cylinder")
    read_cylinder(os, tank, o);
  else if (shape == "stl")
    read_stl_shape(os, o, meshes);
  else
    read_prism(os, o);
  read_motion(os, dim, o);
  read_floating(os, o);
  o.rotation_deg = os.real("rotation", 0.0, -360, 360);
  if (os.has("pivot")) {
    o.pivot = os.vec("pivot", dim);
    o.pivot_given = true;
  }
  if (dim == 2)
    check_inside_tank<2>(os, tank, o);
  else
    check_inside_tank<3>(os, tank, o);
  return o;
}

// Every [[obstacle]] block, array copies expanded; names unique.
void read_obstacles(Section& top, CaseConfig& c) {
  MeshCache meshes;
  for (auto& os : top.blocks("obstacle")) {
    const auto shifts = read_copies(os, c.dimension);
    if (shifts.empty()) {
      c.obstacles.push_back(read_obstacle(os, c.dimension, c.tank.interior, {}, meshes));
    } else {
      for (std::size_t k = 0; k < shifts.size(); ++k) {
        Section copy = os.again();
        copy.node("array");
        copy.node("offsets");
        auto o = read_obstacle(copy, c.dimension, c.tank.interior, shifts[k], meshes);
        o.name += fmt::format("_{}", k + 1);
        c.obstacles.push_back(o);
        if (k + 1 == shifts.size()) copy.finish();
      }
      os.node("name"), os.node("shape");  // read through the copies
    }
    for (std::size_t j = 0; j + 1 < c.obstacles.size(); ++j)
      if (c.obstacles[j].name == c.obstacles.back().name)
        os.fail("name", fmt::format("obstacle name '{}' is used twice", c.obstacles.back().name));
    if (shifts.empty()) os.finish();
  }
}

// Water-level outputs of [output]: gauge_interval, profile_times,
// profile_spacing and (3D) profile_y.
void read_water_level_output(Section& os, CaseConfig& c) {
  const Box& tank = c.tank.interior;
  c.output.gauge_interval = os.real("gauge_interval", c.output.series_interval, 0, 1e6);
  if (const toml::node* n = os.node("profile_times")) {
    auto a = n->as_array();
    if (!a) os.fail("profile_times", "expected an array of times in s, e.g. [0.25, 0.5]");
    for (const auto& e : *a) {
      Real t;
      if (auto f = e.as_floating_point())
        t = f->get();
      else if (auto iv = e.as_integer())
        t = static_cast<Real>(iv->get());
      else
        os.fail("profile_times", "every entry is a number (s)");
      if (!std::isfinite(t) || t < 0) os.fail("profile_times", fmt::format("time {} must be finite and >= 0", t));
      if (!c.output.profile_times.empty() && t <= c.output.profile_times.back())
        os.fail("profile_times", "times must increase");
      c.output.profile_times.push_back(t);
    }
  }
  c.output.profile_spacing = os.real("profile_spacing", c.particles.dx, 0, tank.hi[0] - tank.lo[0], true);
  if (c.dimension == 3) {
    c.output.profile_y = os.real("profile_y", c.output.profile_y, tank.lo[1], tank.hi[1]);
  }
}

// Every number of the case must be finite: TOML allows nan and inf, and no
// key of a case means anything with them. Checked once over the whole tree
// (overrides applied), so no key can forget it.
void require_finite(const toml::node& n, const std::string& key, const std::string& file,
                    const OverrideMap& overrides) {
  if (auto t = n.as_table()) {
    for (const auto& [k, v] : *t)
      require_finite(v, key.empty() ? std::string(k.str()) : key + "." + std::string(k.str()), file, overrides);
  } else if (auto a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i)
      require_finite(*a->get(i), fmt::format("{}[{}]", key, i), file, overrides);
  } else if (auto f = n.as_floating_point(); f && !std::isfinite(f->get())) {
    const std::string what = fmt::format("{} is not a finite number; every number of a case must be finite", f->get());
    for (const auto& [path, spec] : overrides)
      if (key == path || key.rfind(path + ".", 0) == 0 || key.rfind(path + "[", 0) == 0)
        throw CaseError(spec, 0, key, what);
    throw CaseError(source_file(n, file), source_line(n), key, what);
  }
}

// [case]: name, description, dimension.
void read_case_table(Section& top, CaseConfig& c) {
  auto cs = top.sub("case");
  if (!cs) top.fail("case", "required section [case] is missing");
  c.name = cs->string("name", std::nullopt);
  if (c.name.empty() || c.name.find_first_of("/\\") != std::string::npos)
    cs->fail("name", "must be a non-empty name without slashes");
  c.description = cs->string("description", std::string());
  c.dimension = static_cast<int>(cs->integer("dimension", 0, 2, 3));
  if (c.dimension == 0) cs->fail("dimension", "required key is missing (2 or 3)");
  cs->finish();
}

// [tank]: the interior box and its open sides (default: the top).
void read_tank(Section& top, CaseConfig& c) {
  const int dim = c.dimension;
  auto ts = top.sub("tank");
  if (!ts) top.fail("tank", "required section [tank] is missing");
  c.tank.interior.lo = ts->vec("min", dim);
  c.tank.interior.hi = ts->vec("max", dim);
  for (int d = 0; d < dim; ++d)
    if (component(c.tank.interior.hi, d) <= component(c.tank.interior.lo, d))
      ts->fail("max", "every entry must exceed tank.min");
  const std::string axes = dim == 2 ? "xz" : "xyz";
  component(c.tank.open, dim - 1)[1] = true;  // default: open top
  if (const toml::node* n = ts->node("open")) {
    c.tank.open = {};
    auto a = n->as_array();
    if (!a) ts->fail("open", "expected an array of sides such as [\"z+\", \"x+\"]");
    for (const auto& e : *a) {
      auto s = e.as_string();
      bool ok = false;
      if (s && s->get().size() == 2) {
        for (int d = 0; d < dim; ++d)
          if (s->get()[0] == component(axes, d) && (s->get()[1] == '-' || s->get()[1] == '+')) {
            component(c.tank.open, d)[s->get()[1] == '+' ? 1 : 0] = true;
            ok = true;
          }
      }
      if (!ok)
        ts->fail("open", fmt::format("unknown side {}; sides are {}- and {}+ for each axis ({})",
                                     e.is_string() ? "\"" + std::string(e.as_string()->get()) + "\"" : "entry", "axis",
                                     "axis", dim == 2 ? "x, z" : "x, y, z"));
    }
  }
  ts->finish();
}

// [[fluid]] blocks: boxes of water inside the tank.
void read_fluid(Section& top, CaseConfig& c) {
  const Box& tank = c.tank.interior;
  for (auto& fs : top.blocks("fluid")) {
    FluidBlock b;
    b.line = source_line(fs.table());
    b.box.lo = fs.vec("min", c.dimension);
    b.box.hi = fs.vec("max", c.dimension);
    for (int d = 0; d < c.dimension; ++d) {
      if (component(b.box.hi, d) <= component(b.box.lo, d)) fs.fail("max", "every entry must exceed min");
      const Real tol = 1e-9 * (component(tank.hi, d) - component(tank.lo, d));
      if (component(b.box.lo, d) < component(tank.lo, d) - tol) fs.fail("min", "fluid block lies outside the tank");
      if (component(b.box.hi, d) > component(tank.hi, d) + tol) fs.fail("max", "fluid block lies outside the tank");
    }
    fs.finish();
    c.fluid.push_back(b);
  }
}

// [wet_bed], then the check that the case holds water at all.
void read_wet_bed(Section& top, CaseConfig& c) {
  const int vz = c.dimension - 1;
  if (auto ws = top.sub("wet_bed")) {
    c.wet_bed_depth = ws->real("depth", 0.0, 0, component(c.tank.interior.hi, vz) - component(c.tank.interior.lo, vz));
    c.wet_bed_line = source_line(ws->table());
    ws->finish();
  }
  if (c.fluid.empty() && c.wet_bed_depth <= 0)
    top.fail_section("the case has no water: add a [[fluid]] block or a [wet_bed] depth");
}

// [particles], and a bound on the particle count.
void read_particles(Section& top, CaseConfig& c) {
  const Box& tank = c.tank.interior;
  auto ps = top.sub("particles");
  if (!ps) top.fail("particles", "required section [particles] is missing");
  Real min_extent = 1e300;
  for (int d = 0; d < c.dimension; ++d)
    min_extent = std::min(min_extent, component(tank.hi, d) - component(tank.lo, d));
  c.particles.dx = ps->real("dx", std::nullopt, 0, min_extent / 4, true);
  c.particles.lattice =
      ps->choice<Lattice>("lattice", Lattice::Cartesian, choices({Lattice::Cartesian, Lattice::Staggered}));
  c.particles.h_over_dx = ps->real("h_over_dx", 1.3, 0.5, 3.0);
  c.particles.fill = ps->choice<FillRule>("fill", FillRule::Exact, choices({FillRule::Exact, FillRule::Nearest}));
  ps->finish();
  double count = 1;
  for (int d = 0; d < c.dimension; ++d) count *= (component(tank.hi, d) - component(tank.lo, d)) / c.particles.dx + 4;
  if (count > 2e9) ps->fail("dx", fmt::format("spacing too fine: up to {:.3g} particles in the tank", count));
  // A block filled to the nearest whole number of layers holds another depth
  // and mass of water than the case says: refused unless asked for.
  if (c.particles.fill == FillRule::Exact)
    for (const auto& m : fill_mismatches(c))
      throw CaseError(c.file, m.line, m.key,
                      fmt::format("{} {}; give sizes or a spacing that fit, or set particles.fill = \"nearest\" to "
                                  "fill the nearest whole number of layers",
                                  m.what, m.detail));
}

// [boundary]: the wall model, its layers and the repulsive walls' force law.
void read_boundary(Section& top, CaseConfig& c) {
  auto bs = top.sub("boundary");
  if (!bs) return;
  auto& b = c.boundary;
  b.model = bs->choice<BoundaryKind>("model", BoundaryKind::Dynamic,
                                     choices({BoundaryKind::Dynamic, BoundaryKind::Mdbc, BoundaryKind::Repulsive}));
  // mDBC wants walls as deep as the kernel support, at the fluid's number density.
  const bool mdbc = b.model == BoundaryKind::Mdbc;
  b.layers = static_cast<int>(bs->integer("layers", mdbc ? 3 : 2, 1, 8));
  b.layout = bs->choice<WallLayout>("layout", mdbc ? WallLayout::Cartesian : WallLayout::Staggered,
                                    choices({WallLayout::Staggered, WallLayout::Cartesian}));
  b.slip = bs->choice<WallSlip>("slip", WallSlip::NoSlip, choices({WallSlip::NoSlip, WallSlip::FreeSlip}));
  if (b.slip == WallSlip::FreeSlip && !mdbc) bs->fail("slip", "free_slip needs the wall normals of model = \"mdbc\"");
  b.ghost_transition = bs->choice<GhostTransition>("ghost_transition", GhostTransition::Step,
                                                   choices({GhostTransition::Smooth, GhostTransition::Step}));
  // Repulsive walls (read whatever the model, like every other key).
  b.spacing_ratio = bs->real("spacing_ratio", 0.5, 0.05, 1.0, true);
  b.cutoff_ratio = bs->real("cutoff_ratio", 1.5, 0.25, 2.5, true);
  b.strength = bs->real("strength", 2e-4, 0, 1);
  b.depth_coefficient = bs->real("depth_coefficient", 1.0, 0, 10);
  b.impact_coefficient = bs->real("impact_coefficient", 0.4, 0, 10);
  bs->finish();
}

// The tables of [physics]: viscosity, density_diffusion, density_filter.
void read_viscosity(Section& vs, ViscosityConfig& v) {
  v.model = vs.choice<ViscosityKind>(
      "model", ViscosityKind::Artificial,
      choices({ViscosityKind::Artificial, ViscosityKind::Laminar, ViscosityKind::LaminarSps, ViscosityKind::Riemann}));
  // riemann: alpha is an optional artificial viscosity beside it, none by default.
  v.alpha = vs.real("alpha", v.model == ViscosityKind::Riemann ? 0.0 : 0.1, 0, 10);
  v.nu0 = vs.real("nu0", 0.893e-6, 0, 10);
  v.cs = vs.real("cs", 0.12, 0, 1);
  v.ci = vs.real("ci", 0.0066, 0, 1);
  v.eta = vs.real("eta", 3, 0, 100);
  vs.finish();
}

void read_diffusion(Section& ds, DiffusionConfig& dd) {
  dd.model = ds.choice<DiffusionKind>(
      "model", DiffusionKind::None,
      choices({DiffusionKind::None, DiffusionKind::MolteniColagrossi, DiffusionKind::Fourtakas}));
  dd.delta = ds.real("delta", 0.1, 0, 1);
  ds.finish();
}

void read_filter(Section& fs, FilterConfig& f) {
  f.model = fs.choice<FilterModel>("model", FilterModel::None,
                                   choices({FilterModel::None, FilterModel::Shepard, FilterModel::Mls}));
  f.every = static_cast<int>(fs.integer("every", 30, 1, 1000000));
  fs.finish();
}

void read_shifting(Section& ss, ShiftingConfig& sh) {
  sh.model = ss.choice<ShiftingKind>("model", ShiftingKind::None, choices({ShiftingKind::None, ShiftingKind::Fickian}));
  sh.scaling = ss.choice<ShiftScaling>("scaling", ShiftScaling::Velocity,
                                       choices({ShiftScaling::Velocity, ShiftScaling::Fixed}));
  sh.coefficient = ss.real("coefficient", 1.0, 0, 100);
  sh.anticlump = ss.real("anticlump", 0.2, 0, 10);
  sh.exponent = static_cast<int>(ss.integer("exponent", 4, 0, 16));
  sh.surface_ratio = ss.real("surface_ratio", 0.75, 0, 1);
  sh.splash_ratio = ss.real("splash_ratio", 0.5, 0, 1);
  if (sh.splash_ratio > sh.surface_ratio) ss.fail("splash_ratio", "must not exceed surface_ratio");
  sh.max_shift = ss.real("max_shift", 0.1, 0, 1, true);
  sh.correct_fields = ss.boolean("correct_fields", false);
  ss.finish();
}

void read_tensile(Section& ts, TensileConfig& t) {
  t.model = ts.choice<TensileKind>("model", TensileKind::None, choices({TensileKind::None, TensileKind::Monaghan}));
  t.epsilon = ts.real("epsilon", 0.2, 0, 10);
  t.epsilon_positive = ts.real("epsilon_positive", 0.0, 0, 10);
  t.exponent = static_cast<int>(ts.integer("exponent", 4, 1, 16));
  ts.finish();
}

// [physics]; c0 defaults to 10 sqrt(g h_swl) when neither c0 nor c0_coefficient is given.
void read_physics(Section& top, CaseConfig& c) {
  auto& ph = c.physics;
  if (auto phs = top.sub("physics")) {
    ph.rho0 = phs->real("rho0", 1000.0, 0, 1e5, true);
    ph.gravity = phs->real("gravity", 9.81, 0, 1000);
    ph.gamma = phs->real("gamma", 7.0, 1, 20, true);
    if (phs->has("c0") && phs->has("c0_coefficient"))
      phs->fail("c0_coefficient", "give either c0 (m/s) or c0_coefficient, not both");
    ph.c0 = phs->real("c0", 0.0, 0, 1e5);
    ph.c0_coefficient = phs->real("c0_coefficient", 0.0, 0, 1000);
    ph.xsph_epsilon = phs->real("xsph", 0.5, 0, 1);
    ph.kernel = phs->choice<KernelKind>(
        "kernel", KernelKind::Wendland,
        choices({KernelKind::Wendland, KernelKind::CubicSpline, KernelKind::Quadratic, KernelKind::Gaussian}));
    // has() first: an absent table is no candidate for "did you mean".
    auto table = [&](const char* k) { return phs->has(k) ? phs->sub(k) : std::nullopt; };
    if (auto vs = table("viscosity")) {
      read_viscosity(*vs, ph.viscosity);
      // Free slip mirrors the pair's relative velocity; the SPS stress and
      // the Riemann term have wall forms of their own.
      const auto m = ph.viscosity.model;
      if (c.boundary.slip == WallSlip::FreeSlip && m != ViscosityKind::Artificial && m != ViscosityKind::Laminar)
        vs->fail("model", fmt::format("boundary.slip = \"free_slip\" works with the artificial or laminar "
                                      "viscosity, not \"{}\"",
                                      name_of(m)));
    }
    if (auto ds = table("density_diffusion")) read_diffusion(*ds, ph.density_diffusion);
    ph.kernel_correction = phs->boolean("kernel_correction", false);
    if (auto fs = table("density_filter")) read_filter(*fs, ph.density_filter);
    // shifting = "fickian" (defaults) or a table of the model and its coefficients.
    if (const toml::node* sn = phs->has("shifting") ? phs->node("shifting") : nullptr; sn && sn->is_string())
      ph.shifting.model = phs->choice<ShiftingKind>("shifting", ShiftingKind::None,
                                                    choices({ShiftingKind::None, ShiftingKind::Fickian}));
    else if (auto ss = table("shifting"))
      read_shifting(*ss, ph.shifting);
    if (auto ts = table("tensile_correction")) read_tensile(*ts, ph.tensile_correction);
    phs->finish();
  }
  if (ph.c0 == 0 && ph.c0_coefficient == 0) ph.c0_coefficient = 10;
}

// [time]
void read_time(Section& top, CaseConfig& c) {
  auto tms = top.sub("time");
  if (!tms) return;
  c.time.end = tms->real("end", 1.0, 0, 1e6, true);
  c.time.cfl = tms->real("cfl", 0.2, 0, 1, true);
  c.time.integrator =
      tms->choice<IntegratorKind>("integrator", IntegratorKind::PredictorCorrector,
                                  choices({IntegratorKind::PredictorCorrector, IntegratorKind::Symplectic,
                                           IntegratorKind::Verlet, IntegratorKind::Beeman}));
  c.time.verlet_euler_every = static_cast<int>(tms->integer("verlet_euler_every", 50, 1, 1000000));
  c.time.max_steps = tms->integer("max_steps", 0, 0, 1L << 40);
  tms->finish();
}

// [output]: intervals, checkpoints and the water-level outputs.
void read_output(Section& top, CaseConfig& c) {
  c.output.profile_spacing = c.particles.dx;
  c.output.profile_y = c.dimension == 3 ? 0.5 * (c.tank.interior.lo[1] + c.tank.interior.hi[1]) : 0;
  auto os = top.sub("output");
  if (!os) {
    c.output.gauge_interval = c.output.series_interval;
    return;
  }
  c.output.frame_interval = os->real("frame_interval", 0.05, 0, 1e6);
  c.output.series_interval = os->real("series_interval", 0.005, 0, 1e6);
  c.output.frames = os->boolean("frames", true);
  c.output.force_interval = os->real("force_interval", 0.001, 0, 1e6);
  c.output.probe_interval = os->real("probe_interval", 0.005, 0, 1e6);
  c.output.force_lowpass_hz = os->real("force_lowpass_hz", 0, 0, 1e9);
  c.output.sensor_interval = os->real("sensor_interval", 0.001, 0, 1e6);
  c.output.sensor_lowpass_hz = os->real("sensor_lowpass_hz", 0, 0, 1e9);
  c.output.checkpoint_interval = os->real("checkpoint_interval", 0, 0, 1e6);
  c.output.checkpoint_wall = os->real("checkpoint_wall", 600, 0, 1e9);
  read_water_level_output(*os, c);
  // 0 means every step (frames: first and last). Anything else must let the
  // next output time advance: at least 1e-7 s and 1e-9 of the end time (a
  // smaller step vanishes in the time's rounding and the run never ends).
  const Real min_interval = std::max(1e-7, 1e-9 * c.time.end);
  for (const auto& [key, v] : {std::pair<const char*, Real>{"frame_interval", c.output.frame_interval},
                               {"series_interval", c.output.series_interval},
                               {"force_interval", c.output.force_interval},
                               {"probe_interval", c.output.probe_interval},
                               {"gauge_interval", c.output.gauge_interval},
                               {"sensor_interval", c.output.sensor_interval}})
    if (v > 0 && v < min_interval)
      os->fail(key, fmt::format("interval {:.3g} s is below the smallest, {:.3g} s (1e-7 s and 1e-9 of time.end); "
                                "give 0 for every step",
                                v, min_interval));
  os->finish();
}

// The `name` of a [[gauge]] or [[probe]] block: non-empty, none of the
// `forbidden` characters (it heads a CSV column), and not in `taken` yet.
template <class Named>
std::string block_name(Section& s, const std::vector<Named>& taken, const char* forbidden, const char* rule,
                       const char* used_twice) {
  std::string name = s.string("name", std::nullopt);
  if (name.empty() || name.find_first_of(forbidden) != std::string::npos) s.fail("name", rule);
  for (const auto& other : taken)
    if (other.name == name) s.fail("name", fmt::format(fmt::runtime(used_twice), name));
  return name;
}

// [[gauge]] blocks: a name and the horizontal position, inside the tank.
void read_gauges(Section& top, CaseConfig& c) {
  const Box& tank = c.tank.interior;
  for (auto& gs : top.blocks("gauge")) {
    GaugeConfig g;
    // The name is a CSV column header.
    g.name = block_name(gs, c.gauges, ",\"\n\r", "must be non-empty, without commas, quotes or line breaks",
                        "gauge name '{}' is used twice");
    g.at[0] = gs.real("x", std::nullopt, tank.lo[0], tank.hi[0]);
    if (c.dimension == 3) g.at[1] = gs.real("y", std::nullopt, tank.lo[1], tank.hi[1]);
    gs.finish();
    c.gauges.push_back(g);
  }
}

// [[probe]] blocks: a name and a point inside the tank.
void read_probes(Section& top, CaseConfig& c) {
  const Box& tank = c.tank.interior;
  for (auto& pr : top.blocks("probe")) {
    ProbeConfig p;
    p.name = block_name(pr, c.probes, ", \"", "must be a non-empty name without commas, spaces or quotes",
                        "a probe named '{}' exists already");
    p.at = pr.vec("at", c.dimension);
    for (int d = 0; d < c.dimension; ++d)
      if (component(p.at, d) < component(tank.lo, d) || component(p.at, d) > component(tank.hi, d))
        pr.fail("at", "the probe lies outside the tank");
    p.line = source_line(pr.table());
    pr.finish();
    c.probes.push_back(p);
  }
}

// [[sensor]] blocks: a name, a point of a wall face inside the tank, the
// face's normal into the water (normalised) and the sensing diameter. That
// the point is on a wall is checked against the particles (check_sensors).
void read_sensors(Section& top, CaseConfig& c) {
  const Box& tank = c.tank.interior;
  for (auto& ss : top.blocks("sensor")) {
    SensorConfig s;
    // The name heads the CSV column <name>_Pa.
    s.name = block_name(ss, c.sensors, ", \"\n\r", "must be a non-empty name without commas, spaces or quotes",
                        "a sensor named '{}' exists already");
    s.at = ss.vec("at", c.dimension);
    for (int d = 0; d < c.dimension; ++d)
      if (component(s.at, d) < component(tank.lo, d) || component(s.at, d) > component(tank.hi, d))
        ss.fail("at", "the sensor lies outside the tank (it must be on a wall or obstacle face)");
    s.normal = ss.vec("normal", c.dimension);
    Real n2 = 0;
    for (int d = 0; d < c.dimension; ++d) n2 += component(s.normal, d) * component(s.normal, d);
    if (!(n2 > 1e-24)) ss.fail("normal", "must be a non-zero vector (the face's normal, pointing into the water)");
    // A unit normal stays as given (its resolved copy reads back bit for bit).
    if (std::abs(n2 - 1) > 1e-12)
      for (int d = 0; d < c.dimension; ++d) component(s.normal, d) /= std::sqrt(n2);
    s.diameter = ss.real("diameter", std::nullopt, 0, 1e3, true);
    s.line = source_line(ss.table());
    ss.finish();
    c.sensors.push_back(s);
  }
}

// [health]
void read_health(Section& top, CaseConfig& c) {
  auto hs = top.sub("health");
  if (!hs) return;
  c.health.rho_min_ratio = hs->real("rho_min_ratio", 0.5, 0, 1, true);
  c.health.rho_max_ratio = hs->real("rho_max_ratio", 1.5, 1, 100, true);
  c.health.max_lost_fraction = hs->real("max_lost_fraction", 0.01, 0, 1);
  c.health.density_out =
      hs->choice<DensityOut>("density_out", DensityOut::Stop, choices({DensityOut::Stop, DensityOut::Remove}));
  c.health.max_energy_gain = hs->real("max_energy_gain", 0, 0, 100);
  hs->finish();
}

// Obstacles the chosen wall model cannot carry yet.
void check_wall_model(const CaseConfig& c) {
  // mDBC's ghost offsets are fixed at setup: they follow a translation but not a turn.
  if (c.boundary.model == BoundaryKind::Mdbc)
    for (const auto& o : c.obstacles)
      if (o.motion_rotates || o.floating)
        throw CaseError(
            c.file, o.line, "boundary.model",
            fmt::format("obstacle '{}' rotates (a motion angle column or floating), which the mdbc wall model "
                        "does not follow yet; use model = \"dynamic\"",
                        o.name));
  // Repulsive walls take their strength from one still-water level per case,
  // too stiff under shallow water: they throw a floating body up.
  if (c.boundary.model == BoundaryKind::Repulsive)
    for (const auto& o : c.obstacles)
      if (o.floating)
        throw CaseError(c.file, o.line, "boundary.model",
                        fmt::format("obstacle '{}' is floating, which the repulsive wall model does not carry "
                                    "correctly yet; use model = \"dynamic\"",
                                    o.name));
}

// Whether two obstacles share a point: one inside both, on a grid of `step`
// over the overlap of their bounding boxes.
template <int D>
bool obstacles_overlap(const ObstacleConfig& a, const ObstacleConfig& b, Real step) {
  Vec<D> alo, ahi, blo, bhi, lo, hi;
  obstacle_bounds<D>(a, alo, ahi);
  obstacle_bounds<D>(b, blo, bhi);
  std::array<long, 3> n{1, 1, 1};
  for (int d = 0; d < D; ++d) {
    lo[d] = std::max(alo[d], blo[d]);
    hi[d] = std::min(ahi[d], bhi[d]);
    if (hi[d] <= lo[d]) return false;
    component(n, d) = static_cast<long>((hi[d] - lo[d]) / step) + 1;
  }
  for (long k = 0; k < (D == 3 ? n[2] : 1); ++k)
    for (long jj = 0; jj < n[1]; ++jj)
      for (long ii = 0; ii < n[0]; ++ii) {
        Vec<D> p;
        const long idx[3] = {ii, jj, k};
        for (int d = 0; d < D; ++d) p[d] = std::min(hi[d], lo[d] + (static_cast<Real>(idx[d]) + 0.5) * step);
        if (obstacle_distance<D>(a, p) < 0 && obstacle_distance<D>(b, p) < 0) return true;
      }
  return false;
}

// Overlapping obstacles, tested on a grid of dx/2.
void check_overlaps(const CaseConfig& c) {
  const Real step = 0.5 * c.particles.dx;
  for (std::size_t i = 0; i < c.obstacles.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const auto& a = c.obstacles[i];
      const auto& b = c.obstacles[j];
      if (c.dimension == 2 ? obstacles_overlap<2>(a, b, step) : obstacles_overlap<3>(a, b, step))
        throw CaseError(c.file, a.line, fmt::format("obstacle[{}]", i),
                        fmt::format("obstacle '{}' overlaps obstacle '{}'", a.name, b.name));
    }
}

// Derived quantities: h, the still-water level, c0 and Tait's B.
void derive(CaseConfig& c) {
  const int vz = c.dimension - 1;
  c.h = c.particles.h_over_dx * c.particles.dx;
  c.h_swl = c.wet_bed_depth;
  for (const auto& b : c.fluid)
    c.h_swl = std::max(c.h_swl, component(b.box.hi, vz) - component(c.tank.interior.lo, vz));
  if (c.physics.c0_coefficient > 0) {
    if (c.physics.gravity <= 0)
      throw CaseError(c.file, 0, "physics.c0_coefficient", "needs gravity > 0; give c0 in m/s instead");
    c.physics.c0 = c.physics.c0_coefficient * std::sqrt(c.physics.gravity * c.h_swl);
  }
  if (c.physics.c0 <= 0) throw CaseError(c.file, 0, "physics.c0", "speed of sound must be positive");
  c.tait_b = c.physics.c0 * c.physics.c0 * c.physics.rho0 / c.physics.gamma;
}

// The parsed file with the overrides applied, and where each override came from.
toml::table parse_case(const std::string& path, const std::vector<std::string>& overrides, OverrideMap& origin) {
  {
    std::ifstream probe(path);
    if (!probe) throw CaseError(path, 0, "", "cannot open the case file");
  }
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw CaseError(path, static_cast<int>(e.source().begin.line), "",
                    fmt::format("TOML syntax error at column {}: {}", e.source().begin.column, e.description()));
  }
  for (const auto& o : overrides) {
    apply_override(root, o);
    std::string key = o.substr(0, o.find('='));
    key.erase(key.find_last_not_of(" \t") + 1);
    origin[key] = "--set " + o;
  }
  return root;
}

}  // namespace

CaseConfig read_case(const std::string& path, const std::vector<std::string>& overrides) {
  auto override_map = std::make_shared<OverrideMap>();
  const toml::table root = parse_case(path, overrides, *override_map);
  require_finite(root, "", path, *override_map);

  CaseConfig c;
  c.file = path;
  Section top(root, "", path, override_map);
  top.allow_only();
  // A [sweep] table is read by read_sweep (solver/sweep.hpp); a single run ignores it.
  if (const toml::node* sw = top.node("sweep")) c.sweep_line = std::max(1, source_line(*sw));
  // Section by section, in this order: a later one may depend on an earlier one.
  read_case_table(top, c);
  read_tank(top, c);
  read_fluid(top, c);
  read_obstacles(top, c);
  read_wet_bed(top, c);
  read_particles(top, c);
  read_boundary(top, c);
  read_physics(top, c);
  read_time(top, c);
  read_output(top, c);
  read_gauges(top, c);
  read_probes(top, c);
  read_sensors(top, c);
  read_health(top, c);
  top.finish();
  check_wall_model(c);
  check_overlaps(c);
  derive(c);
  return c;
}

namespace {
std::string vec_str(const std::array<Real, 3>& v, int dim) {
  std::string s = "[";
  for (int d = 0; d < dim; ++d) s += fmt::format("{}{}", d ? ", " : "", component(v, d));
  return s + "]";
}
std::string quoted(const std::string& s) {
  std::ostringstream o;
  o << toml::value<std::string>(s);
  return o.str();
}
// One [[obstacle]] block of the resolved case.
std::string obstacle_toml(const ObstacleConfig& placed, int dim) {
  std::string s;
  // Array copies are written as obstacles of their own, the shift baked in.
  ObstacleConfig o = placed;
  const auto& sh = placed.shift;
  for (std::size_t k = 0; k < 3; ++k) {
    o.lo[k] += sh[k];
    o.hi[k] += sh[k];
    o.center[k] += sh[k];
    o.pivot[k] += sh[k];
    o.translate[k] += sh[k];
  }
  for (auto& v : o.vertices) {
    v[0] += sh[0];
    v[1] += sh[1];
  }
  if (o.shape == ShapeKind::Cylinder && o.length == 0) o.lo[2] = placed.lo[2], o.hi[2] = placed.hi[2];
  s += fmt::format("[[obstacle]]\nname = {}\n", damsph::quoted(o.name));
  auto verts = [&] {
    std::string v = "[";
    for (std::size_t k = 0; k < o.vertices.size(); ++k)
      v += fmt::format("{}[{}, {}]", k ? ", " : "", o.vertices[k][0], o.vertices[k][1]);
    return v + "]";
  };
  switch (o.shape) {
    case ShapeKind::Box:
      s += fmt::format("shape = \"box\"\nmin = {}  # m\nmax = {}  # m\n", vec_str(o.lo, dim), vec_str(o.hi, dim));
      break;
    case ShapeKind::Polygon: s += fmt::format("shape = \"polygon\"\nvertices = {}  # m\n", verts()); break;
    case ShapeKind::Cylinder:
      if (o.length == 0)
        s += fmt::format("shape = \"cylinder\"\ncenter = [{}, {}]  # m\nradius = {}  # m\n", o.center[0], o.center[1],
                         o.radius);
      else
        s += fmt::format("shape = \"cylinder\"\ncenter = {}  # m\naxis = {}\nlength = {}  # m\nradius = {}  # m\n",
                         vec_str(o.center, 3), vec_str(o.axis, 3), o.length, o.radius);
      break;
    case ShapeKind::Mesh:
      s += fmt::format("shape = \"stl\"\nfile = {}\nscale = {}\ntranslate = {}  # m\n", damsph::quoted(o.file),
                       vec_str(o.scale, 3), vec_str(o.translate, 3));
      break;
    case ShapeKind::Prism:
      s += fmt::format("shape = \"prism\"\nvertices = {}  # m\nz_range = [{}, {}]  # m\n", verts(), o.lo[2], o.hi[2]);
      break;
    case ShapeKind::Sphere:
      s += fmt::format("shape = \"sphere\"\ncenter = {}  # m\nradius = {}  # m\n", vec_str(o.center, 3), o.radius);
      break;
  }
  s += fmt::format("rotation = {}  # degrees\n", o.rotation_deg);
  if (o.pivot_given) s += fmt::format("pivot = {}  # m\n", vec_str(o.pivot, dim));
  if (!o.motion.empty()) {
    s += "motion = [";
    for (std::size_t r = 0; r < o.motion.size(); ++r) {
      s += r ? ", [" : "[";
      const int last = dim + (o.motion_rotates ? 1 : 0);
      for (int k = 0; k <= last; ++k) s += fmt::format("{}{}", k ? ", " : "", component(o.motion[r], k));
      s += "]";
    }
    s += o.motion_rotates ? "]  # s, m, degrees\n" : "]  # s, m\n";
    if (o.motion_rotates && dim == 3) s += fmt::format("motion_axis = {}\n", vec_str(o.motion_axis, 3));
  }
  if (o.floating) {
    s += "floating = true\n";
    if (o.density > 0)
      s += fmt::format("density = {}  # kg/m^3\n", o.density);
    else
      s += fmt::format("mass = {}  # kg{}\n", o.mass, dim == 2 ? " per m of width" : "");
  }
  s += "\n";
  return s;
}

}  // namespace

std::string resolved_case_toml(const CaseConfig& c) {
  const int dim = c.dimension;
  std::string s;
  s += "# Resolved case: every key with its value in force (defaults included).\n";
  s += fmt::format("# Derived: h = {:.15g} m, c0 = {:.15g} m/s, Tait B = {:.15g} Pa, h_swl = {:.15g} m\n\n", c.h,
                   c.physics.c0, c.tait_b, c.h_swl);
  s += fmt::format("[case]\nname = {}\ndescription = {}\ndimension = {}\n\n", quoted(c.name), quoted(c.description),
                   dim);
  s += fmt::format("[tank]\nmin = {}  # m\nmax = {}  # m\nopen = [", vec_str(c.tank.interior.lo, dim),
                   vec_str(c.tank.interior.hi, dim));
  const char* axes3 = "xyz";
  bool first = true;
  for (int d = 0; d < dim; ++d)
    for (std::size_t side = 0; side < 2; ++side)
      if (component(c.tank.open, d)[side]) {
        const char ax = dim == 2 && d == 1 ? 'z' : axes3[d];
        s += fmt::format("{}\"{}{}\"", first ? "" : ", ", ax, side ? '+' : '-');
        first = false;
      }
  s += "]\n\n";
  for (const auto& b : c.fluid)
    s += fmt::format("[[fluid]]\nmin = {}  # m\nmax = {}  # m\n\n", vec_str(b.box.lo, dim), vec_str(b.box.hi, dim));
  for (const auto& placed : c.obstacles) s += obstacle_toml(placed, dim);
  s += fmt::format("[wet_bed]\ndepth = {}  # m\n\n", c.wet_bed_depth);
  s += fmt::format("[particles]\ndx = {}  # m\nlattice = \"{}\"\nh_over_dx = {}\nfill = \"{}\"\n\n", c.particles.dx,
                   name_of(c.particles.lattice), c.particles.h_over_dx, name_of(c.particles.fill));
  s += fmt::format(
      "[boundary]\nmodel = \"{}\"\nlayers = {}\nlayout = \"{}\"\nslip = \"{}\"\nghost_transition = \"{}\"\n",
      name_of(c.boundary.model), c.boundary.layers, name_of(c.boundary.layout), name_of(c.boundary.slip),
      name_of(c.boundary.ghost_transition));
  s += fmt::format(
      "spacing_ratio = {}\ncutoff_ratio = {}\nstrength = {}\ndepth_coefficient = {}\nimpact_coefficient = {}\n\n",
      c.boundary.spacing_ratio, c.boundary.cutoff_ratio, c.boundary.strength, c.boundary.depth_coefficient,
      c.boundary.impact_coefficient);
  const auto& v = c.physics.viscosity;
  s += fmt::format(
      "[physics]\nrho0 = {}  # kg/m^3\ngravity = {}  # m/s^2\ngamma = {}\nc0 = {}  # m/s\nxsph = {}\n"
      "kernel = \"{}\"\n"
      "viscosity = {{ model = \"{}\", alpha = {}, nu0 = {}, cs = {}, ci = {}, eta = {} }}  # nu0 in m^2/s\n"
      "density_diffusion = {{ model = \"{}\", delta = {} }}\n"
      "density_filter = {{ model = \"{}\", every = {} }}\n"
      "kernel_correction = {}\n"
      "shifting = {{ model = \"{}\", scaling = \"{}\", coefficient = {}, anticlump = {}, exponent = {}, "
      "surface_ratio = {}, splash_ratio = {}, max_shift = {}, correct_fields = {} }}\n"
      "tensile_correction = {{ model = \"{}\", epsilon = {}, epsilon_positive = {}, exponent = {} }}\n\n",
      c.physics.rho0, c.physics.gravity, c.physics.gamma, c.physics.c0, c.physics.xsph_epsilon,
      name_of(c.physics.kernel), name_of(v.model), v.alpha, v.nu0, v.cs, v.ci, v.eta,
      name_of(c.physics.density_diffusion.model), c.physics.density_diffusion.delta,
      name_of(c.physics.density_filter.model), c.physics.density_filter.every, c.physics.kernel_correction,
      name_of(c.physics.shifting.model), name_of(c.physics.shifting.scaling), c.physics.shifting.coefficient,
      c.physics.shifting.anticlump, c.physics.shifting.exponent, c.physics.shifting.surface_ratio,
      c.physics.shifting.splash_ratio, c.physics.shifting.max_shift, c.physics.shifting.correct_fields,
      name_of(c.physics.tensile_correction.model), c.physics.tensile_correction.epsilon,
      c.physics.tensile_correction.epsilon_positive, c.physics.tensile_correction.exponent);
  s += fmt::format("[time]\nend = {}  # s\ncfl = {}\nintegrator = \"{}\"\nverlet_euler_every = {}\nmax_steps = {}\n\n",
                   c.time.end, c.time.cfl, name_of(c.time.integrator), c.time.verlet_euler_every, c.time.max_steps);
  s += fmt::format("[output]\nframe_interval = {}  # s\nseries_interval = {}  # s\nframes = {}\n",
                   c.output.frame_interval, c.output.series_interval, c.output.frames);
  s += fmt::format("gauge_interval = {}  # s\nprofile_times = [", c.output.gauge_interval);
  for (std::size_t k = 0; k < c.output.profile_times.size(); ++k)
    s += fmt::format("{}{}", k ? ", " : "", c.output.profile_times[k]);
  s += fmt::format("]  # s\nprofile_spacing = {}  # m\n", c.output.profile_spacing);
  if (dim == 3) s += fmt::format("profile_y = {}  # m\n", c.output.profile_y);
  s += fmt::format("force_interval = {}  # s\nprobe_interval = {}  # s\nforce_lowpass_hz = {}  # Hz, plots only\n",
                   c.output.force_interval, c.output.probe_interval, c.output.force_lowpass_hz);
  s += fmt::format("sensor_interval = {}  # s\nsensor_lowpass_hz = {}  # Hz\n", c.output.sensor_interval,
                   c.output.sensor_lowpass_hz);
  s += fmt::format("checkpoint_interval = {}  # s\ncheckpoint_wall = {}  # s of wall clock\n\n",
                   c.output.checkpoint_interval, c.output.checkpoint_wall);
  for (const auto& p : c.probes)
    s += fmt::format("[[probe]]\nname = \"{}\"\nat = {}  # m\n\n", p.name, vec_str(p.at, dim));
  for (const auto& q : c.sensors)
    s += fmt::format("[[sensor]]\nname = \"{}\"\nat = {}  # m\nnormal = {}\ndiameter = {}  # m\n\n", q.name,
                     vec_str(q.at, dim), vec_str(q.normal, dim), q.diameter);
  for (const auto& g : c.gauges) {
    s += fmt::format("[[gauge]]\nname = {}\nx = {}  # m\n", quoted(g.name), g.at[0]);
    if (dim == 3) s += fmt::format("y = {}  # m\n", g.at[1]);
    s += "\n";
  }
  s += fmt::format(
      "[health]\nrho_min_ratio = {}\nrho_max_ratio = {}\nmax_lost_fraction = {}\ndensity_out = {}\nmax_energy_gain = "
      "{}\n",
      c.health.rho_min_ratio, c.health.rho_max_ratio, c.health.max_lost_fraction, quoted(name_of(c.health.density_out)),
      c.health.max_energy_gain);
  return s;
}

}  // namespace damsph
