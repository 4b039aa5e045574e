#include "damsph/io/files.hpp"

#include "damsph/io/json.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace damsph {

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
    f.write(content.data(), static_cast<std::streamsize>(content.size()));
    if (!f) throw std::runtime_error("write failed: " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

std::string summary_field(const std::string& json, const std::string& key) {
  const Json j = Json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return {};
  const auto it = j.find(key);
  if (it == j.end() || !(it->is_string() || it->is_number())) return {};
  return it->is_string() ? it->get<std::string>() : it->dump();
}

}  // namespace damsph
