// Parsing of the CLI's compound values (WxH, X,Y,Z, ...) with Usage errors that name the flag.
#pragma once

#include <CLI/CLI.hpp>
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

// An option whose value must lie in [lo, hi], its default shown in --help.
template <class T, class Lo, class Hi>
CLI::Option* addRangedOption(CLI::App& cmd, const std::string& name, T& value,
                             const std::string& help, Lo lo, Hi hi) {
  return cmd.add_option(name, value, help)->check(CLI::Range(lo, hi))->capture_default_str();
}

// One policy for every numeric option of every command (main.cpp applies it after the commands
// register): floating-point values must be finite (CLI11 takes "nan" and "inf" as numbers),
// unsigned ones must not be negative (CLI11 would wrap -5 to 2^64-5). Both are usage errors.
void guardNumericOptions(CLI::App& app);
// Parse errors printed as "volcast: error: ..." like every other error.
std::string failureMessage(const CLI::App* app, const CLI::Error& e);

}  // namespace volcast::cli
