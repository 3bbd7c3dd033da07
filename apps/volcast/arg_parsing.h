// Parsing of the CLI's compound values (WxH, X,Y,Z, ...) with Usage errors that name the flag.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace volcast::cli {

std::vector<double> parseNumberList(const std::string& flag, const std::string& text,
                                    size_t minCount, size_t maxCount);
// Exactly count comma-separated integers (sign allowed; range checks are the caller's).
std::vector<int64_t> parseIntegerList(const std::string& flag, const std::string& text,
                                      size_t count);
std::array<int, 2> parseSize(const std::string& flag, const std::string& text);  // "WxH"

}  // namespace volcast::cli
