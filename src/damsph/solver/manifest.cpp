#include "damsph/solver/manifest.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace damsph::manifest {

int line_of(const toml::node& n) { return std::max(1, static_cast<int>(n.source().begin.line)); }
int line_of(const toml::key& k) { return std::max(1, static_cast<int>(k.source().begin.line)); }

toml::table parse_file(const std::string& file) {
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw CaseError(file, static_cast<int>(e.source().begin.line), "",
                    fmt::format("TOML syntax error: {}", e.description()));
  }
}

void allow_only(const std::string& file, const toml::table& t, const std::string& prefix,
                const std::vector<std::string>& allowed, const std::string& hint) {
  for (const auto& [k, n] : t)
    if (std::find(allowed.begin(), allowed.end(), std::string(k.str())) == allowed.end())
      throw CaseError(file, line_of(k), (prefix.empty() ? "" : prefix + ".") + std::string(k.str()),
                      hint.empty() ? "unknown key" : "unknown key (" + hint + ")");
}

std::string read_string(const std::string& file, const toml::table& t, const std::string& prefix,
                        const std::string& key, const std::string& def) {
  const toml::node* n = t.get(key);
  if (!n) return def;
  const auto* s = n->as_string();
  if (!s) throw CaseError(file, line_of(*n), prefix + "." + key, "expected a string");
  return s->get();
}

}  // namespace damsph::manifest
