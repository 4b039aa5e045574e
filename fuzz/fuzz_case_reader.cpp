// libFuzzer target: the case reader on arbitrary text. Bad input must end in
// a CaseError (file, line, key); anything else (a crash, another exception,
// a sanitizer report) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "damsph/case/case_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // read_case takes a path: one scratch file per process, rewritten each time.
  static const std::string path = "/tmp/damsph_fuzz_case_" + std::to_string(getpid()) + ".toml";
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const damsph::CaseConfig c = damsph::read_case(path);
    // An accepted case must also print as a resolved case.
    (void)damsph::resolved_case_toml(c);
  } catch (const damsph::CaseError&) {
  }
  return 0;
}
