#include "arg_parsing.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "volcast/error.h"
#include "volcast/render_options.h"

namespace volcast::cli {

namespace {

// The comma-separated items of text, empty ones included ("" is one empty item).
std::vector<std::string> splitAtCommas(const std::string& text) {
  std::vector<std::string> items;
  size_t pos = 0;
  for (;;) {
    const size_t comma = text.find(',', pos);
    if (comma == std::string::npos) {
      items.push_back(text.substr(pos));
      return items;
    }
    items.push_back(text.substr(pos, comma - pos));
    pos = comma + 1;
  }
}

}  // namespace

std::vector<double> parseNumberList(const std::string& flag, const std::string& text,
                                    size_t minCount, size_t maxCount) {
  std::vector<double> out;
  for (const std::string& item : splitAtCommas(text)) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) {
      throw Error(ErrorKind::Usage,
                  flag + ": expected " + std::to_string(minCount) +
                      (maxCount > minCount ? "-" + std::to_string(maxCount) : "") +
                      " comma-separated numbers, found '" + text + "'");
    }
    out.push_back(v);
  }
  if (out.size() < minCount || out.size() > maxCount) {
    throw Error(ErrorKind::Usage, flag + ": expected " + std::to_string(minCount) +
                                      (maxCount > minCount ? "-" + std::to_string(maxCount) : "") +
                                      " numbers, found " + std::to_string(out.size()) + " in '" +
                                      text + "'");
  }
  return out;
}

std::vector<int64_t> parseIntegerList(const std::string& flag, const std::string& text,
                                      size_t count) {
  std::vector<int64_t> out;
  for (const std::string& item : splitAtCommas(text)) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(item.c_str(), &end, 10);
    if (item.empty() || end != item.c_str() + item.size() || errno == ERANGE) {
      throw Error(ErrorKind::Usage, flag + ": expected " + std::to_string(count) +
                                        " comma-separated whole numbers, found '" + text + "'");
    }
    out.push_back(int64_t(v));
  }
  if (out.size() != count) {
    throw Error(ErrorKind::Usage, flag + ": expected " + std::to_string(count) +
                                      " whole numbers, found " + std::to_string(out.size()) +
                                      " in '" + text + "'");
  }
  return out;
}

std::array<int, 2> parseSize(const std::string& flag, const std::string& text) {
  const size_t x = text.find('x');
  auto parseSide = [&](const std::string& s) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || v < 1 || v > RenderOptions::kMaxImageSide) {
      throw Error(ErrorKind::Usage, flag + ": expected WxH with each side in 1.." +
                                        std::to_string(RenderOptions::kMaxImageSide) + ", found '" +
                                        text + "'");
    }
    return int(v);
  };
  if (x == std::string::npos) {
    const int s = parseSide(text);
    return {s, s};
  }
  return {parseSide(text.substr(0, x)), parseSide(text.substr(x + 1))};
}

namespace {
std::string finiteNumber(std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && !std::isfinite(v)) return "expected a finite number, found " + text;
  return "";
}
std::string notNegative(std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first != std::string::npos && text[first] == '-') {
    return "expected a number >= 0, found " + text;
  }
  return "";
}
}  // namespace

void guardNumericOptions(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    const std::string type = o->get_type_name();
    if (type == "FLOAT") o->check(CLI::Validator(finiteNumber, "", "finite"));
    if (type == "UINT") o->check(CLI::Validator(notNegative, "", "non-negative"));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    guardNumericOptions(*sub);
}

std::string failureMessage(const CLI::App* app, const CLI::Error& e) {
  return "volcast: error: " + CLI::FailureMessage::simple(app, e);
}

}  // namespace volcast::cli
