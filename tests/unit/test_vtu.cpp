// write_vtu's particle sets: a frame's fluid and walls files split the store
// between them, each in store order, across several fills of the writer's
// buffer; an empty set is a valid file with no points.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "damsph/io/vtu.hpp"
#include "test_util.hpp"

using namespace damsph;
namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The XML attribute `key` of the first element whose text contains `where`.
std::string attribute(const std::string& file, const std::string& where, const std::string& key) {
  const auto at = file.find(where);
  if (at == std::string::npos) return {};
  const auto start = file.rfind('<', at);
  const auto k = file.find(key + "=\"", start);
  const auto v = k + key.size() + 2;
  return file.substr(v, file.find('"', v) - v);
}

// The appended values of the array `name`: its offset points at a UInt64
// byte count and the raw values after the '_' that opens the appended data.
template <class T>
std::vector<T> values(const std::string& file, const std::string& name) {
  const auto offset = std::stoull(attribute(file, "Name=\"" + name + "\"", "offset"));
  const auto base = file.find("<AppendedData encoding=\"raw\">");
  const auto data = file.find('_', base) + 1 + offset;
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, file.data() + data, sizeof bytes);
  std::vector<T> out(bytes / sizeof(T));
  if (bytes > 0) std::memcpy(out.data(), file.data() + data + sizeof bytes, bytes);  // no null memcpy target
  return out;
}

// 10007 particles (three buffer fills of 4096), walls and fluid interleaved
// as a sort by cell leaves them.
void fill(Particles<3>& P) {
  const std::size_t n = 10007;
  P.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    P.id[i] = static_cast<std::uint32_t>((i * 7) % n);  // 10007 is prime: a permutation
    const bool wall = i % 3 == 0 || i % 5 == 0;
    P.kind[i] = static_cast<std::uint8_t>(wall ? Kind::Boundary : Kind::Fluid);
    P.body[i] = wall ? static_cast<std::uint8_t>(1 + i % 2) : 0;
    for (int d = 0; d < 3; ++d) {
      P.x[d][i] = static_cast<double>(i) + 0.25 * d;
      P.v[d][i] = 0.001 * static_cast<double>(i) - d;
    }
    P.rho[i] = 1000 + 1e-3 * static_cast<double>(i);
  }
}
}  // namespace

TEST(Vtu, FluidAndWallFilesSplitTheStoreInStoreOrder) {
  Particles<3> P;
  fill(P);
  const auto dir = test::temp_dir("vtu_split");
  write_vtu<3>(dir / "all.vtu", P, 0.5, ParticleSet::All);
  write_vtu<3>(dir / "fluid.vtu", P, 0.5, ParticleSet::Fluid);
  write_vtu<3>(dir / "walls.vtu", P, 0.5, ParticleSet::Walls);
  const std::string all = read(dir / "all.vtu"), fluid = read(dir / "fluid.vtu"), walls = read(dir / "walls.vtu");

  for (const auto* set : {&fluid, &walls}) {
    const bool is_fluid = set == &fluid;
    std::vector<std::uint32_t> ids;
    std::vector<double> points, velocity, density;
    std::vector<std::uint8_t> body;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.is_fluid(i) != is_fluid) continue;
      ids.push_back(P.id[i]);
      body.push_back(P.body[i]);
      density.push_back(P.rho[i]);
      for (int d = 0; d < 3; ++d) {
        points.push_back(P.x[d][i]);
        velocity.push_back(P.v[d][i]);
      }
    }
    const std::size_t n = ids.size();
    SCOPED_TRACE(is_fluid ? "fluid" : "walls");
    EXPECT_EQ(attribute(*set, "<Piece", "NumberOfPoints"), std::to_string(n));
    EXPECT_EQ(attribute(*set, "<Piece", "NumberOfCells"), std::to_string(n));
    EXPECT_EQ(values<std::uint32_t>(*set, "id"), ids);
    EXPECT_EQ(values<double>(*set, "Points"), points);
    EXPECT_EQ(values<double>(*set, "velocity"), velocity);
    EXPECT_EQ(values<double>(*set, "density"), density);
    EXPECT_EQ(values<std::uint8_t>(*set, "body"), body);
    EXPECT_EQ(values<std::uint8_t>(*set, "kind"), std::vector<std::uint8_t>(n, is_fluid ? 0 : 1));
    // One vertex cell per point of this file.
    const auto conn = values<std::int64_t>(*set, "connectivity"), offs = values<std::int64_t>(*set, "offsets");
    ASSERT_EQ(conn.size(), n);
    ASSERT_EQ(offs.size(), n);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_EQ(conn[k], static_cast<std::int64_t>(k));
      EXPECT_EQ(offs[k], static_cast<std::int64_t>(k + 1));
    }
    EXPECT_EQ(values<std::uint8_t>(*set, "types"), std::vector<std::uint8_t>(n, 1));
    EXPECT_EQ(attribute(*set, "Name=\"TimeValue\"", "NumberOfTuples"), "1");
  }
  // Together: every particle once, and the whole store still writes as before.
  const auto nf = values<std::uint32_t>(fluid, "id").size(), nw = values<std::uint32_t>(walls, "id").size();
  EXPECT_EQ(nf + nw, P.size());
  EXPECT_GT(nf, 4096u);
  EXPECT_GT(nw, 4096u);
  EXPECT_EQ(values<std::uint32_t>(all, "id"), P.id);
  EXPECT_FALSE(fs::exists(dir / "fluid.vtu.tmp"));
}

TEST(Vtu, AnEmptySetIsAFileWithNoPoints) {
  Particles<2> P;
  P.resize(5);
  for (std::size_t i = 0; i < 5; ++i) {
    P.kind[i] = static_cast<std::uint8_t>(Kind::Boundary);
    P.id[i] = static_cast<std::uint32_t>(i);
  }
  const auto dir = test::temp_dir("vtu_empty");
  write_vtu<2>(dir / "fluid.vtu", P, 0.0, ParticleSet::Fluid);
  const std::string f = read(dir / "fluid.vtu");
  EXPECT_EQ(attribute(f, "<Piece", "NumberOfPoints"), "0");
  for (const char* name : {"Points", "velocity", "density", "id", "connectivity"})
    EXPECT_TRUE(values<char>(f, name).empty()) << name;
  EXPECT_EQ(f.substr(f.size() - 11), "</VTKFile>\n");
}
