#include "damsph/io/json.hpp"

#include <cmath>

#include "damsph/io/files.hpp"

namespace damsph {

Json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  // Exactly representable whole numbers print as integers, as fmt's {} does.
  if (v == std::trunc(v) && std::fabs(v) < 9007199254740992.0) return static_cast<long long>(v);
  return v;
}

std::string json_text(const Json& j) { return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

Json read_json(const std::filesystem::path& p) {
  return Json::parse(read_text(p), nullptr, /*allow_exceptions=*/false);
}

}  // namespace damsph
