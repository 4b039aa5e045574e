// Case-file reading: defaults, overrides, and every documented error with
// its file, line and key (docs/case-file.md, "Errors").
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "damsph/case/case_config.hpp"
#include "damsph/case/case_schema.hpp"
#include "test_util.hpp"

using namespace damsph;

namespace {
const char* kGood = R"(# line 1
[case]
name = "t"
dimension = 2

[tank]
min = [0.0, 0.0]
max = [1.0, 0.5]

[[fluid]]
min = [0.0, 0.0]
max = [0.25, 0.2]

[particles]
dx = 0.01
)";

// Replaces the first occurrence of `from` in the good case.
std::string edit(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto k = s.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  return s.replace(k, from.size(), to);
}

struct Expect {
  int line;
  std::string key;
  std::string words;
};

void expect_error(const std::string& text, const Expect& e, const std::vector<std::string>& sets = {}) {
  try {
    test::case_from_text(text, sets);
    FAIL() << "no error for: " << e.words;
  } catch (const CaseError& err) {
    EXPECT_EQ(err.line(), e.line) << err.what();
    EXPECT_EQ(err.key(), e.key) << err.what();
    EXPECT_NE(std::string(err.what()).find(e.words), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find(".toml"), std::string::npos) << "no file in: " << err.what();
  }
}
}  // namespace

TEST(CaseFile, DefaultsAndDerivedValues) {
  const auto c = test::case_from_text(kGood);
  EXPECT_EQ(c.dimension, 2);
  EXPECT_DOUBLE_EQ(c.particles.h_over_dx, 1.3);
  EXPECT_DOUBLE_EQ(c.h, 0.013);
  EXPECT_DOUBLE_EQ(c.h_swl, 0.2);
  EXPECT_NEAR(c.physics.c0, 10 * std::sqrt(9.81 * 0.2), 1e-12);  // default c0 = 10 sqrt(g h_swl)
  EXPECT_NEAR(c.tait_b, c.physics.c0 * c.physics.c0 * 1000 / 7, 1e-9);
  EXPECT_DOUBLE_EQ(c.time.cfl, 0.2);
  EXPECT_TRUE(c.tank.open[1][1]);  // open top by default
  EXPECT_FALSE(c.tank.open[0][1]);
}

TEST(CaseFile, ResolvedCaseReadsBackIdentically) {
  const auto c =
      test::case_from_text(kGood, {"physics.c0=15", "tank.open=[\"z+\", \"x+\"]", "health.density_out=remove"});
  const auto again = test::case_from_text(resolved_case_toml(c));
  EXPECT_EQ(resolved_case_toml(c), resolved_case_toml(again));
  EXPECT_DOUBLE_EQ(again.physics.c0, 15);
  EXPECT_TRUE(again.tank.open[0][1]);
  EXPECT_EQ(again.health.density_out, DensityOut::Remove);
  EXPECT_EQ(test::case_from_text(kGood).health.density_out, DensityOut::Stop);
}

TEST(CaseFile, OverridesReplaceAnyKey) {
  const auto c =
      test::case_from_text(kGood, {"particles.dx=0.005", "fluid[0].max=[0.3, 0.1]", "physics.viscosity.alpha=0.02",
                                   "particles.lattice=staggered", "particles.fill=nearest"});
  EXPECT_DOUBLE_EQ(c.particles.dx, 0.005);
  EXPECT_EQ(c.particles.fill, FillRule::Nearest);
  EXPECT_DOUBLE_EQ(c.fluid[0].box.hi[0], 0.3);
  EXPECT_DOUBLE_EQ(c.physics.viscosity.alpha, 0.02);
  EXPECT_EQ(c.particles.lattice, Lattice::Staggered);
}

TEST(CaseFile, UnknownKeyNamesLineAndKey) {
  expect_error(edit("dx = 0.01", "dx = 0.01\nspacing = 3"), {16, "particles.spacing", "unknown key"});
  expect_error(edit("[particles]", "[particle]"), {14, "particle", "unknown key"});
}

TEST(CaseFile, WrongType) {
  expect_error(edit("dx = 0.01", "dx = \"fine\""), {15, "particles.dx", "expected a number"});
  expect_error(edit("dimension = 2", "dimension = 2.5"), {4, "case.dimension", "expected an integer"});
  expect_error(edit("max = [1.0, 0.5]", "max = 1.0"), {8, "tank.max", "expected an array"});
}

TEST(CaseFile, OutOfRange) {
  expect_error(edit("dx = 0.01", "dx = -0.01"), {15, "particles.dx", "out of range"});
  expect_error(edit("dimension = 2", "dimension = 4"), {4, "case.dimension", "out of range"});
  expect_error(edit("dx = 0.01", "dx = 0.01\nh_over_dx = 9"), {16, "particles.h_over_dx", "out of range"});
}

TEST(CaseFile, FluidOutsideTheTank) {
  expect_error(edit("max = [0.25, 0.2]", "max = [1.25, 0.2]"), {12, "fluid[0].max", "outside the tank"});
}

TEST(CaseFile, WrongVectorLengthAndChoice) {
  expect_error(edit("min = [0.0, 0.0]", "min = [0.0, 0.0, 0.0]"), {7, "tank.min", "expected 2 numbers"});
  expect_error(edit("dx = 0.01", "dx = 0.01\nlattice = \"hexagonal\""), {16, "particles.lattice", "unknown choice"});
  expect_error(edit("max = [1.0, 0.5]", "max = [1.0, 0.5]\nopen = [\"top\"]"), {9, "tank.open", "unknown side"});
}

TEST(CaseFile, MissingRequiredKey) {
  expect_error(edit("dx = 0.01", ""), {14, "particles.dx", "required key is missing"});
}

TEST(CaseFile, SyntaxError) { expect_error(edit("dx = 0.01", "dx = = 0.01"), {15, "", "TOML syntax error"}); }

TEST(CaseFile, UnreadableFile) {
  try {
    read_case("/nonexistent/damsph.toml");
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/damsph.toml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(CaseFile, BadOverrideIsReported) {
  try {
    test::case_from_text(kGood, {"particles.dx=-1"});
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key(), "particles.dx");
    EXPECT_NE(std::string(e.what()).find("--set particles.dx=-1"), std::string::npos) << e.what();
  }
}

TEST(CaseFile, BoundaryModelChoicesAndRepulsiveKeys) {
  const std::string k = std::string(kGood) + "\n[boundary]\n";
  // An unknown model lists the choices, repulsive among them.
  expect_error(k + "model = \"repulsiv\"\n", {18, "boundary.model", "repulsive"});
  expect_error(k + "model = \"repulsive\"\ncutoff_ratio = 5\n", {19, "boundary.cutoff_ratio", "out of range"});
  expect_error(k + "model = \"repulsive\"\nspacing_ratio = 0\n", {19, "boundary.spacing_ratio", "out of range"});
  expect_error(k + "model = \"repulsive\"\nstrength = \"high\"\n", {19, "boundary.strength", "expected a number"});
  // A good one reads, and its resolved case reads back identically.
  const auto c = test::case_from_text(k + "model = \"repulsive\"\ncutoff_ratio = 1.25\n");
  EXPECT_EQ(c.boundary.model, BoundaryKind::Repulsive);
  EXPECT_DOUBLE_EQ(c.boundary.cutoff_ratio, 1.25);
  EXPECT_DOUBLE_EQ(c.boundary.spacing_ratio, 0.5);
  const auto again = test::case_from_text(resolved_case_toml(c));
  EXPECT_EQ(resolved_case_toml(again), resolved_case_toml(c));
}

TEST(CaseFile, FreeSlipNeedsMdbcAndAMirroredViscosity) {
  const std::string k = std::string(kGood) + "\n[boundary]\n";
  expect_error(k + "slip = \"free_slip\"\n", {18, "boundary.slip", "model = \"mdbc\""});
  expect_error(k + "model = \"mdbc\"\nslip = \"free\"\n", {19, "boundary.slip", "free_slip"});
  expect_error(k + "model = \"mdbc\"\nslip = \"free_slip\"\n[physics]\nviscosity = { model = \"riemann\" }\n",
               {21, "physics.viscosity.model", "artificial or laminar"});
  const auto c = test::case_from_text(k + "model = \"mdbc\"\nslip = \"free_slip\"\n");
  EXPECT_EQ(c.boundary.slip, WallSlip::FreeSlip);
  EXPECT_EQ(test::case_from_text(kGood).boundary.slip, WallSlip::NoSlip);
  EXPECT_EQ(test::case_from_text(resolved_case_toml(c)).boundary.slip, WallSlip::FreeSlip);
}

TEST(CaseFile, TensileCorrectionIsReadCheckedAndWrittenBack) {
  const std::string k = std::string(kGood) + "\n[physics]\n";  // line 18 on
  expect_error(k + "tensile_correction = { model = \"monahan\" }\n",
               {18, "physics.tensile_correction.model", "monaghan"});
  expect_error(k + "tensile_correction = { model = \"monaghan\", epsilon = -0.1 }\n",
               {18, "physics.tensile_correction.epsilon", "0"});
  expect_error(k + "tensile_correction = { model = \"monaghan\", exponent = 0 }\n",
               {18, "physics.tensile_correction.exponent", "1"});
  expect_error(k + "tensile_correction = { model = \"monaghan\", eps = 0.2 }\n",
               {18, "physics.tensile_correction.eps", ""});
  EXPECT_EQ(test::case_from_text(kGood).physics.tensile_correction.model, TensileKind::None);
  const auto c = test::case_from_text(k + "tensile_correction = { model = \"monaghan\", epsilon_positive = 0.01 }\n");
  const auto& t = c.physics.tensile_correction;
  EXPECT_EQ(t.model, TensileKind::Monaghan);
  EXPECT_EQ(t.epsilon, 0.2);
  EXPECT_EQ(t.epsilon_positive, 0.01);
  EXPECT_EQ(t.exponent, 4);
  const auto back = test::case_from_text(resolved_case_toml(c)).physics.tensile_correction;
  EXPECT_EQ(back.model, TensileKind::Monaghan);
  EXPECT_EQ(back.epsilon_positive, 0.01);
}

// TOML allows nan and inf; no number of a case may be either (one check over
// the whole file, wherever the number sits).
TEST(CaseFile, EveryNumberMustBeFinite) {
  const std::string k = std::string(kGood) + "\n[[obstacle]]\nname = \"gate\"\nshape = \"polygon\"\n";  // lines 17-19
  const std::string tri = "vertices = [[0.5, 0.0], [0.7, 0.0], [0.6, 0.1]]\n";
  expect_error(k + tri + "motion = [[0.0, 0.0, 0.0], [nan, 0.1, 0.0]]\n", {21, "obstacle[0].motion[1][0]", "finite"});
  expect_error(k + tri + "motion = [[0.0, 0.0, 0.0], [1.0, nan, 0.0]]\n", {21, "obstacle[0].motion[1][1]", "finite"});
  expect_error(k + "vertices = [[0.5, 0.0], [nan, 0.0], [0.6, 0.1]]\n", {20, "obstacle[0].vertices[1][0]", "finite"});
  expect_error(k + "vertices = [[0.5, 0.0], [inf, 0.0], [0.6, 0.1]]\n", {20, "obstacle[0].vertices[1][0]", "finite"});
  expect_error(k + tri + "offsets = [[0.0, 0.0], [-inf, 0.0]]\n", {21, "obstacle[0].offsets[1][0]", "finite"});
  expect_error(edit("dx = 0.01", "dx = 0.01\nh_over_dx = +inf"), {16, "particles.h_over_dx", "finite"});
  // From --set: named as such.
  try {
    test::case_from_text(k + tri, {"obstacle[0].vertices=[[0.5, 0.0], [0.7, nan], [0.6, 0.1]]"});
    FAIL() << "a nan vertex from --set was accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key(), "obstacle[0].vertices[1][1]");
    EXPECT_NE(std::string(e.what()).find("--set obstacle[0].vertices="), std::string::npos) << e.what();
  }
}

// A tiny positive interval would never let the next output time advance.
TEST(CaseFile, OutputIntervalsAreZeroOrAboveTheSmallest) {
  const std::string k = std::string(kGood) + "\n[output]\n";  // line 17
  for (const std::string key :
       {"frame_interval", "series_interval", "force_interval", "probe_interval", "gauge_interval"}) {
    expect_error(k + key + " = 1e-300\n", {18, "output." + key, "below the smallest"});
    expect_error(k + key + " = 5e-8\n", {18, "output." + key, "below the smallest"});
    EXPECT_NO_THROW(test::case_from_text(k + key + " = 0\n")) << key;
    EXPECT_NO_THROW(test::case_from_text(k + key + " = 1e-7\n")) << key;
  }
  // 1e-9 of the end time for long runs.
  expect_error(k + "series_interval = 1e-5\n[time]\nend = 1e5\n",
               {18, "output.series_interval", "the smallest, 0.0001 s"});
  // Named as coming from --set.
  try {
    test::case_from_text(kGood, {"output.frame_interval=1e-300"});
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key(), "output.frame_interval");
    EXPECT_NE(std::string(e.what()).find("--set output.frame_interval=1e-300"), std::string::npos) << e.what();
  }
}

TEST(CaseFile, UnknownKeysSuggestTheClosestName) {
  expect_error(edit("dx = 0.01", "dx = 0.01\nh_over_xd = 1.3"),
               {16, "particles.h_over_xd", "did you mean 'h_over_dx'?"});
  expect_error(edit("[particles]", "[particle]"), {14, "particle", "did you mean 'particles'?"});
  // Nothing close: no suggestion.
  expect_error(edit("dx = 0.01", "dx = 0.01\ncolour = 3"), {16, "particles.colour", "unknown key (see"});
}

// A misspelt required key is reported as unknown, not as missing.
TEST(CaseFile, UnknownKeyBeforeMissingOne) {
  expect_error(edit("dx = 0.01", "dxx = 0.01"), {15, "particles.dxx", "did you mean 'dx'?"});
  expect_error(edit("name = \"t\"", "nmae = \"t\""), {3, "case.nmae", "did you mean 'name'?"});
}

TEST(CaseFile, SyntaxErrorNamesLineAndColumn) {
  expect_error(edit("dx = 0.01", "dx = = 0.01"), {15, "", "TOML syntax error at column"});
}

TEST(CaseFile, OverrideErrorsSayTheyCameFromSet) {
  try {
    test::case_from_text(kGood, {"particles.dxx=0.01"});
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'dx'?"), std::string::npos) << e.what();
  }
  try {
    test::case_from_text(kGood, {"time.cfl=[1, "});
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set time.cfl=[1, ", 0), 0u) << e.what();
  }
}

// The documentation check: every key the reader accepts (case_schema(), which
// the reader checks its own reads against) has a row in docs/case-file.md.
namespace {

// The words (letters, digits, '_') inside the `code spans` of TEXT.
std::vector<std::string> code_words(const std::string& text) {
  std::vector<std::string> words;
  bool in_code = false;
  std::string cur;
  for (const char ch : text + " ") {
    const bool word_char = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
    if (in_code && word_char) {
      cur += ch;
      continue;
    }
    if (!cur.empty()) words.push_back(cur), cur.clear();
    if (ch == '`') in_code = !in_code;
  }
  return words;
}

bool contains(const std::vector<std::string>& v, const std::string& w) {
  return std::find(v.begin(), v.end(), w) != v.end();
}

// Keys of SCHEMA that the Markdown DOC does not document, as "section.key".
// A section is documented under a heading that names it (`[name]` or
// `[[name]]`), up to the next heading; a key, by a table row there whose
// first cell holds the key in code. A nested table without a heading of its
// own may be documented in the nearest ancestor's rows whose first cell also
// names its last part (`[sweep.report]` `rows`). A key that is a section of
// its own is documented by that section's heading or rows.
std::vector<std::string> undocumented_keys(const std::vector<SchemaSection>& schema, const std::string& doc) {
  std::map<std::string, std::vector<std::vector<std::string>>> rows;  // section -> first-cell words of each row
  std::vector<std::string> current;
  std::istringstream in(doc);
  bool fence = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) fence = !fence;
    if (fence) continue;
    if (line.rfind("#", 0) == 0) {
      current.clear();
      bool in_code = false;
      std::string span;
      for (const char ch : line) {
        if (ch == '`') {
          if (in_code && span.size() > 2 && span.front() == '[' && span.back() == ']')
            current.push_back(
                span.substr(span.find_first_not_of('['), span.find_last_not_of(']') - span.find_first_not_of('[') + 1));
          in_code = !in_code;
          span.clear();
        } else if (in_code) {
          span += ch;
        }
      }
      for (const auto& name : current) rows[name];  // the heading alone documents the section
    } else if (line.rfind("|", 0) == 0 && line.find("---") == std::string::npos) {
      const auto end = line.find('|', 1);
      const auto words = code_words(line.substr(1, end == std::string::npos ? std::string::npos : end - 1));
      for (const auto& name : current) rows[name].push_back(words);
    }
  }
  auto rows_of = [&](const std::string& section) -> std::optional<std::vector<std::vector<std::string>>> {
    if (auto it = rows.find(section); it != rows.end()) return it->second;
    const std::string last = section.substr(section.rfind('.') + 1);
    for (std::string p = section; p.find('.') != std::string::npos;) {
      p = p.substr(0, p.rfind('.'));
      if (auto it = rows.find(p); it != rows.end()) {
        std::vector<std::vector<std::string>> mine;
        for (const auto& r : it->second)
          if (contains(r, last)) mine.push_back(r);
        if (mine.empty()) return std::nullopt;
        return mine;
      }
    }
    return std::nullopt;
  };
  auto is_section = [&](const std::string& name) {
    return std::any_of(schema.begin(), schema.end(), [&](const SchemaSection& s) { return s.name == name; });
  };
  std::vector<std::string> missing;
  for (const auto& s : schema) {
    const std::string section(s.name);
    const auto mine = rows_of(section);
    for (const auto k : s.keys) {
      const std::string key(k), child = section.empty() ? key : section + "." + key;
      bool ok = mine && std::any_of(mine->begin(), mine->end(), [&](const auto& r) { return contains(r, key); });
      if (!ok && is_section(child)) ok = rows_of(child).has_value();
      if (!ok) missing.push_back(section.empty() ? key : section + "." + key);
    }
  }
  return missing;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}

}  // namespace

TEST(CaseFile, EveryAcceptedKeyIsDocumented) {
  std::ifstream f(test::source_dir() / "docs" / "case-file.md");
  ASSERT_TRUE(f) << "cannot read docs/case-file.md";
  std::stringstream doc;
  doc << f.rdbuf();
  const auto missing = undocumented_keys(case_schema(), doc.str());
  EXPECT_TRUE(missing.empty()) << "keys the case reader accepts but docs/case-file.md does not document in their "
                                  "section: "
                               << joined(missing);
}

// The check itself, on a small schema and page: what it counts as documented.
TEST(CaseFile, DocumentationCheckFindsEachMissingKey) {
  const std::vector<SchemaSection> schema = {
      {"", {"alpha", "beta", "gamma"}}, {"alpha", {"one", "two", "three", "sub"}},
      {"alpha.sub", {"x", "y"}},        {"beta", {"p"}},
      {"beta.rep", {"r", "s"}},         {"gamma", {"q"}},
  };
  const std::string doc = R"(# Page
### `[alpha]`
| Key | Type |
|---|---|
| `one`, `two` | number |
| `sub` | table `{ x, y }` |

Text naming `three` outside a table does not count.

#### `[alpha.sub]`
| `x` | number |

```toml
[beta]
| `p` | in a code block: not a row |
```

## `[[beta]]` blocks
| `p` | number |
| `[beta.rep]` `r` | number |
| `s` | not in the rep row |
)";
  EXPECT_EQ(joined(undocumented_keys(schema, doc)), "gamma, alpha.three, alpha.sub.y, beta.rep.s, gamma.q");
}
