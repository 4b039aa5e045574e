#include "damsph/io/vtu.hpp"

#include <fmt/format.h>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "damsph/io/files.hpp"

namespace damsph {

namespace {
// One appended array: its XML element and the source of its values. Frames
// are streamed array by array through a small buffer, so writing one costs
// a fixed few hundred KiB instead of a copy of the whole store.
struct Array {
  std::string vtk_type, name;
  int components = 1;  // in the file (2D vectors are written as 3)
  std::size_t value_bytes = 8;
  const std::vector<Real>* real[3] = {};                                 // Real components (2D: x, z)
  const void* raw = nullptr;                                             // integer arrays: contiguous values
  enum class Gen { None, Index, IndexPlusOne, Vertex } gen = Gen::None;  // cell arrays
  int dim_components = 1;                                                // Real components in the store

  std::uint64_t bytes(std::size_t n) const { return n * static_cast<std::size_t>(components) * value_bytes; }
};

template <int Dim>
Array real_array(const std::string& name, const std::vector<std::vector<Real>*>& comps) {
  Array a;
  a.vtk_type = "Float64";
  a.name = name;
  a.dim_components = static_cast<int>(comps.size());
  a.components = comps.size() == 1 ? 1 : 3;
  for (std::size_t d = 0; d < comps.size(); ++d) a.real[d] = comps[d];
  return a;
}

// Whether store index i belongs in the file.
struct Pick {
  ParticleSet which;
  const std::vector<std::uint8_t>& kind;
  std::span<const std::uint8_t> skip;
  bool every() const { return which == ParticleSet::All && skip.empty(); }
  bool operator()(std::size_t i) const {
    if (!skip.empty() && skip[i] != 0) return false;
    if (which == ParticleSet::All) return true;
    return (kind[i] == static_cast<std::uint8_t>(Kind::Fluid)) == (which == ParticleSet::Fluid);
  }
};

// The values of the picked particles among store indices [i0, i1) of a
// stored array into buf (bytes), in file order; returns the byte count.
template <int Dim>
std::size_t fill_stored(const Array& a, const Pick& pick, std::size_t i0, std::size_t i1, std::vector<char>& buf) {
  buf.resize((i1 - i0) * static_cast<std::size_t>(a.components) * a.value_bytes);
  char* out = buf.data();
  if (a.real[0]) {
    auto* o = reinterpret_cast<double*>(out);
    for (std::size_t i = i0; i < i1; ++i) {
      if (!pick(i)) continue;
      if (a.components == 1) {
        *o++ = (*a.real[0])[i];
      } else if (Dim == 2) {  // (x, z) -> (x, 0, z)
        *o++ = (*a.real[0])[i];
        *o++ = 0.0;
        *o++ = (*a.real[1])[i];
      } else {
        for (int d = 0; d < 3; ++d) *o++ = (*a.real[d])[i];
      }
    }
    return static_cast<std::size_t>(reinterpret_cast<char*>(o) - out);
  }
  const auto* src = static_cast<const char*>(a.raw);
  if (pick.every()) {
    std::memcpy(out, src + i0 * a.value_bytes, (i1 - i0) * a.value_bytes);
    return (i1 - i0) * a.value_bytes;
  }
  char* o = out;
  for (std::size_t i = i0; i < i1; ++i)
    if (pick(i)) {
      std::memcpy(o, src + i * a.value_bytes, a.value_bytes);
      o += a.value_bytes;
    }
  return static_cast<std::size_t>(o - out);
}

// Cells [k0, k1) of a generated cell array (one vertex per point).
std::size_t fill_cells(const Array& a, std::size_t k0, std::size_t k1, std::vector<char>& buf) {
  buf.resize((k1 - k0) * a.value_bytes);
  char* out = buf.data();
  for (std::size_t k = k0; k < k1; ++k) {
    if (a.gen == Array::Gen::Vertex) {
      out[k - k0] = 1;  // VTK_VERTEX
    } else {
      const auto v = static_cast<std::int64_t>(a.gen == Array::Gen::Index ? k : k + 1);
      std::memcpy(out + (k - k0) * 8, &v, 8);
    }
  }
  return buf.size();
}

// The store's output fields, in registry order.
template <int Dim>
std::vector<Array> field_arrays(const Particles<Dim>& P) {
  std::vector<Array> fields;
  for (const auto& f : P.registry.fields()) {
    if (!f.output) continue;
    std::visit(
        [&](const auto& comps) {
          using T = typename std::decay_t<decltype(*comps[0])>::value_type;
          if constexpr (std::is_same_v<T, Real>) {
            fields.push_back(real_array<Dim>(f.name, comps));
          } else {
            Array a;
            a.vtk_type = std::is_same_v<T, std::uint32_t> ? "UInt32" : "UInt8";
            a.name = f.name;
            a.value_bytes = sizeof(T);
            a.raw = comps[0]->data();
            fields.push_back(a);
          }
        },
        f.components);
  }
  return fields;
}

// One vertex cell per point: generated, not stored.
std::vector<Array> cell_arrays() {
  auto cell_array = [](const char* name, const char* type, Array::Gen gen, std::size_t value_bytes) {
    Array a;
    a.vtk_type = type;
    a.name = name;
    a.gen = gen;
    a.value_bytes = value_bytes;
    return a;
  };
  return {cell_array("connectivity", "Int64", Array::Gen::Index, 8),
          cell_array("offsets", "Int64", Array::Gen::IndexPlusOne, 8),
          cell_array("types", "UInt8", Array::Gen::Vertex, 1)};
}

// The XML part of the file up to the appended block's first byte; the
// arrays' offsets into that one block: points, then fields, then cells.
std::string vtu_header(const std::vector<Array>& points, const std::vector<Array>& fields,
                       const std::vector<Array>& cells, std::size_t n, double time) {
  std::uint64_t offset = 0;
  auto headers = [&](const std::vector<Array>& group) {
    std::string h;
    for (const auto& a : group) {
      h += fmt::format(
          "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>\n",
          a.vtk_type, a.name, a.components, offset);
      offset += sizeof(std::uint64_t) + a.bytes(n);
    }
    return h;
  };
  const std::string h_points = headers(points);
  const std::string h_fields = headers(fields);
  const std::string h_cells = headers(cells);
  std::string s;
  s += "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  s += "  <UnstructuredGrid>\n";
  s += fmt::format(
      "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
      "format=\"ascii\">{:.17g}</DataArray>\n    </FieldData>\n",
      time);
  s += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  s += "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n" + h_fields + "      </PointData>\n";
  s += "      <Points>\n" + h_points + "      </Points>\n";
  s += "      <Cells>\n" + h_cells + "      </Cells>\n";
  s += "    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  return s;
}

// The store indices [lo, hi) that hold a piece of a set, and its size.
struct StoreRange {
  std::size_t lo = 0, hi = 0, n = 0;
};

StoreRange piece_range(const Pick& pick, std::size_t size, VtuPiece piece) {
  std::size_t m = 0;  // members of the set
  for (std::size_t i = 0; i < size; ++i) m += pick(i) ? 1 : 0;
  const std::size_t first = piece.index * m / piece.count, last = (piece.index + 1) * m / piece.count;
  StoreRange r{size, size, last - first};
  std::size_t k = 0;  // members before store index i
  for (std::size_t i = 0; i < size; ++i) {
    if (!pick(i)) continue;
    if (k == first) r.lo = i;
    if (k == last) {
      r.hi = i;
      break;
    }
    ++k;
  }
  if (r.n == 0) r.lo = r.hi;
  return r;
}

// The position array of a store's files.
template <int Dim>
std::vector<Array> point_arrays(const Particles<Dim>& P) {
  return {real_array<Dim>("Points", std::get<0>(P.registry.find("position")->components))};
}
}  // namespace

template <int Dim>
void write_vtu(const std::filesystem::path& path, const Particles<Dim>& P, double time, ParticleSet which,
               VtuPiece piece, std::span<const std::uint8_t> skip) {
  if (!skip.empty() && skip.size() != P.size()) throw std::logic_error("write_vtu: a skip flag a particle");
  const Pick pick{which, P.kind, skip};
  const StoreRange range = piece_range(pick, P.size(), piece);
  const std::size_t n = range.n;  // points in this file
  const std::vector<Array> points = point_arrays(P);
  const std::vector<Array> fields = field_arrays(P);
  const std::vector<Array> cells = cell_arrays();
  const std::string header = vtu_header(points, fields, cells, n, time);

  // Written whole to a temporary name and renamed, as write_file_atomic does.
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
    f.write(header.data(), static_cast<std::streamsize>(header.size()));
    constexpr std::size_t chunk = 4096;  // particles per buffer fill
    std::vector<char> buf;
    for (const auto* group : {&points, &fields, &cells})
      for (const auto& a : *group) {
        const std::uint64_t bytes = a.bytes(n);
        f.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
        // Stored arrays walk the whole store and keep the picked particles;
        // cell arrays are generated for the n points.
        const std::size_t begin = group == &cells ? 0 : range.lo, end = group == &cells ? n : range.hi;
        for (std::size_t i0 = begin; i0 < end; i0 += chunk) {
          const std::size_t i1 = std::min(end, i0 + chunk);
          const std::size_t len = group == &cells ? fill_cells(a, i0, i1, buf) : fill_stored<Dim>(a, pick, i0, i1, buf);
          f.write(buf.data(), static_cast<std::streamsize>(len));
        }
      }
    const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
    f.write(tail.data(), static_cast<std::streamsize>(tail.size()));
    if (!f) throw std::runtime_error("write failed: " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

template <int Dim>
void write_pvtu(const std::filesystem::path& path, const Particles<Dim>& P, const std::vector<std::string>& pieces) {
  auto declare = [](const std::vector<Array>& group) {
    std::string h;
    for (const auto& a : group)
      h += fmt::format("      <PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n", a.vtk_type, a.name,
                       a.components);
    return h;
  };
  std::string s;
  s += "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  s += "  <PUnstructuredGrid GhostLevel=\"0\">\n";
  s += "    <PPointData Scalars=\"density\" Vectors=\"velocity\">\n" + declare(field_arrays(P)) + "    </PPointData>\n";
  s += "    <PPoints>\n" + declare(point_arrays(P)) + "    </PPoints>\n";
  for (const auto& f : pieces) s += fmt::format("    <Piece Source=\"{}\"/>\n", f);
  s += "  </PUnstructuredGrid>\n</VTKFile>\n";
  write_file_atomic(path, s);
}

void PvdSeries::add(double time, std::vector<PvdPart> parts) {
  frames_.emplace_back(time, std::move(parts));
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  // Parts of one timestep become the blocks of a multiblock in ParaView,
  // named by `name`.
  for (const auto& [t, ps] : frames_)
    for (std::size_t k = 0; k < ps.size(); ++k)
      s += fmt::format("    <DataSet timestep=\"{:.9g}\" group=\"\" part=\"{}\" name=\"{}\" file=\"{}\"/>\n", t, k,
                       ps[k].name, ps[k].file);
  s += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(pvd_, s);
}

template void write_vtu<2>(const std::filesystem::path&, const Particles<2>&, double, ParticleSet, VtuPiece,
                           std::span<const std::uint8_t>);
template void write_vtu<3>(const std::filesystem::path&, const Particles<3>&, double, ParticleSet, VtuPiece,
                           std::span<const std::uint8_t>);
template void write_pvtu<2>(const std::filesystem::path&, const Particles<2>&, const std::vector<std::string>&);
template void write_pvtu<3>(const std::filesystem::path&, const Particles<3>&, const std::vector<std::string>&);

}  // namespace damsph
