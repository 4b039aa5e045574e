// Reading the batch files: a suite manifest (validate.toml) and a case's
// [sweep] table share these TOML helpers, so both report errors the same
// way (CaseError with file, line and key).
#pragma once

#include <toml++/toml.h>

#include <string>
#include <vector>

#include "damsph/case/case_config.hpp"

namespace damsph::manifest {

// Line of a node or key; 1 when toml++ knows none (never 0: "line 0" reads as no line).
int line_of(const toml::node& n);
int line_of(const toml::key& k);

// The parsed file; a syntax error is a CaseError at its line.
toml::table parse_file(const std::string& file);

// Throws CaseError for the first key of T not in ALLOWED ("unknown key" and HINT).
void allow_only(const std::string& file, const toml::table& t, const std::string& prefix,
                const std::vector<std::string>& allowed, const std::string& hint = "");

// T[KEY] as a string, DEF when absent; anything else is a CaseError.
std::string read_string(const std::string& file, const toml::table& t, const std::string& prefix,
                        const std::string& key, const std::string& def);

}  // namespace damsph::manifest
