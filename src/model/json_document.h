// JSON documents from outside (TF files, raw sidecars, vtk.js index.json), read one way.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace volcast {

// Checks the nesting (json_limits.h), then parses; a syntax error is BadInput
// "source: JSON: expected <expected>, found <the parser's message>".
nlohmann::json parseJsonDocument(std::string_view text, const std::string& source,
                                 const std::string& expected);

}  // namespace volcast
