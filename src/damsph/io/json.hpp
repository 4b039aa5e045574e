// JSON documents (summary.json, sweep.json, suite.json) through nlohmann's
// library: keys kept in the order written, numbers as JSON numbers.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace damsph {

using Json = nlohmann::ordered_json;

// A number as JSON: null when not finite (JSON has no inf or nan), a whole
// number without ".0" (45, not 45.0), else the shortest round-trip digits.
Json json_number(double v);

// The document as text: two-space indent and a final newline. Strings that
// are not valid UTF-8 get U+FFFD in place of the bad bytes.
std::string json_text(const Json& j);

// The file parsed, or a discarded value (is_discarded()) when it is missing
// or not valid JSON.
Json read_json(const std::filesystem::path& p);

}  // namespace damsph
