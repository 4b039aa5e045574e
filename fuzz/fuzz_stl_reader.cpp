// libFuzzer target: the STL reader and the mesh checks on arbitrary bytes.
// Bad input must end in a MeshError; anything else is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "damsph/geometry/stl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/damsph_fuzz_stl_" + std::to_string(getpid()) + ".stl";
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const damsph::StlFile s = damsph::read_stl(path);
    // A file that reads as a closed mesh answers distance queries.
    const damsph::TriangleMesh mesh(s.triangles);
    (void)mesh.signed_distance(damsph::Vec<3>{0.1, 0.2, 0.3});
  } catch (const damsph::MeshError&) {
  }
  return 0;
}
