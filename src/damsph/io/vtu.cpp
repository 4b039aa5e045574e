#include "damsph/io/vtu.hpp"

#include <cstring>
#include <fmt/format.h>

#include "damsph/io/files.hpp"

namespace damsph {

namespace {
struct Appended {
  std::string header;  // DataArray elements
  std::string data;    // raw bytes after '_'

  template <class T>
  void add(const std::string& vtk_type, const std::string& name, int components, const std::vector<T>& values) {
    header += fmt::format(
        "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>\n",
        vtk_type, name, components, data.size());
    const std::uint64_t bytes = values.size() * sizeof(T);
    data.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    data.append(reinterpret_cast<const char*>(values.data()), bytes);
  }
};

template <int Dim>
std::vector<double> interleave3(const std::vector<std::vector<Real>*>& comps, std::size_t n) {
  // 2D (x, z) -> (x, 0, z); 3D as is; a scalar stays a scalar.
  if (comps.size() == 1) return std::vector<double>(comps[0]->begin(), comps[0]->end());
  std::vector<double> out(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (Dim == 2) {
      out[3 * i] = (*comps[0])[i];
      out[3 * i + 2] = (*comps[1])[i];
    } else {
      for (int d = 0; d < 3; ++d) out[3 * i + static_cast<std::size_t>(d)] = (*comps[static_cast<std::size_t>(d)])[i];
    }
  }
  return out;
}
}  // namespace

template <int Dim>
std::string vtu_document(const Particles<Dim>& P, double time) {
  const std::size_t n = P.size();
  Appended points, fields, cells;

  const auto* pos = P.registry.find("position");
  points.add("Float64", "Points", 3, interleave3<Dim>(std::get<0>(pos->components), n));
  for (const auto& f : P.registry.fields()) {
    if (!f.output) continue;
    std::visit(
        [&](const auto& comps) {
          using T = typename std::decay_t<decltype(*comps[0])>::value_type;
          if constexpr (std::is_same_v<T, Real>) {
            fields.add("Float64", f.name, comps.size() == 1 ? 1 : 3, interleave3<Dim>(comps, n));
          } else if constexpr (std::is_same_v<T, std::uint32_t>) {
            fields.add("UInt32", f.name, 1, *comps[0]);
          } else {
            fields.add("UInt8", f.name, 1, *comps[0]);
          }
        },
        f.components);
  }
  std::vector<std::int64_t> conn(n), offs(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    conn[i] = static_cast<std::int64_t>(i);
    offs[i] = static_cast<std::int64_t>(i + 1);
  }
  cells.add("Int64", "connectivity", 1, conn);
  cells.add("Int64", "offsets", 1, offs);
  cells.add("UInt8", "types", 1, types);

  // One appended block: shift the offsets of the later groups.
  auto shift = [](std::string header, std::size_t by) {
    std::string out;
    std::size_t pos = 0;
    while (true) {
      const auto k = header.find("offset=\"", pos);
      if (k == std::string::npos) break;
      const auto e = header.find('"', k + 8);
      const auto v = std::stoull(header.substr(k + 8, e - k - 8));
      out += header.substr(pos, k + 8 - pos) + std::to_string(v + by);
      pos = e;
    }
    return out + header.substr(pos);
  };
  const std::size_t off_fields = points.data.size();
  const std::size_t off_cells = off_fields + fields.data.size();

  std::string s;
  s += "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  s += "  <UnstructuredGrid>\n";
  s += fmt::format("    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
                   "format=\"ascii\">{:.17g}</DataArray>\n    </FieldData>\n",
                   time);
  s += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  s += "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n" + shift(fields.header, off_fields) +
       "      </PointData>\n";
  s += "      <Points>\n" + points.header + "      </Points>\n";
  s += "      <Cells>\n" + shift(cells.header, off_cells) + "      </Cells>\n";
  s += "    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  s += points.data;
  s += fields.data;
  s += cells.data;
  s += "\n  </AppendedData>\n</VTKFile>\n";
  return s;
}

void PvdSeries::add(double time, const std::string& relative_file) {
  frames_.emplace_back(time, relative_file);
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                  "  <Collection>\n";
  for (const auto& [t, f] : frames_)
    s += fmt::format("    <DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, f);
  s += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(pvd_, s);
}

template std::string vtu_document<2>(const Particles<2>&, double);
template std::string vtu_document<3>(const Particles<3>&, double);

}  // namespace damsph
