#include "io/text_fields.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "volcast/error.h"

namespace volcast::io {

std::string_view trim(std::string_view s) noexcept {
  const auto isSpace = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && isSpace(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back()))
    s.remove_suffix(1);
  return s;
}

std::string toLower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    c = char(std::tolower((unsigned char)c));
  return out;
}

bool startsWith(std::string_view s, std::string_view prefix) noexcept {
  return s.substr(0, prefix.size()) == prefix;
}

bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower((unsigned char)a[i]) != std::tolower((unsigned char)b[i])) return false;
  }
  return true;
}

std::vector<std::string_view> splitWords(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n'))
      ++i;
    std::size_t j = i;
    while (j < s.size() && !(s[j] == ' ' || s[j] == '\t' || s[j] == '\r' || s[j] == '\n'))
      ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string quote(std::string_view s, std::size_t maxChars) {
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < maxChars; ++i) {
    const unsigned char c = (unsigned char)s[i];
    if (c >= 32 && c < 127) {
      out += char(c);
    } else {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (s.size() > maxChars) out += "...";
  return out + "'";
}

std::optional<int64_t> parseInt(std::string_view s) noexcept {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::optional<double> parseDouble(std::string_view s) noexcept {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) {
    return s.front() == '-' ? -std::numeric_limits<double>::infinity()
                            : std::numeric_limits<double>::infinity();
  }
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

int64_t intField(const std::string& file, const std::string& field, std::string_view value) {
  const auto v = parseInt(value);
  if (!v) throwBadInput(file, field, "an integer", quote(value));
  return *v;
}

double doubleField(const std::string& file, const std::string& field, std::string_view value) {
  const auto v = parseDouble(value);
  if (!v) throwBadInput(file, field, "a number", quote(value));
  return *v;
}

namespace {
std::string countText(std::size_t minCount, std::size_t maxCount, const char* what) {
  if (maxCount <= minCount) return std::to_string(minCount) + " " + what;
  return std::to_string(minCount) + " to " + std::to_string(maxCount) + " " + what;
}

// minCount to maxCount words, each parsed by parse (an optional of T); what names them in errors.
template <class T, class Parse>
std::vector<T> listField(const std::string& file, const std::string& field, std::string_view value,
                         std::size_t minCount, std::size_t maxCount, const char* what,
                         Parse parse) {
  const auto words = splitWords(value);
  maxCount = std::max(maxCount, minCount);
  if (words.size() < minCount || words.size() > maxCount) {
    throwBadInput(file, field, countText(minCount, maxCount, what), quote(value));
  }
  std::vector<T> out;
  for (auto w : words) {
    const auto v = parse(w);
    if (!v) throwBadInput(file, field, countText(minCount, maxCount, what), quote(value));
    out.push_back(*v);
  }
  return out;
}
}  // namespace

std::vector<int64_t> intsField(const std::string& file, const std::string& field,
                               std::string_view value, std::size_t minCount, std::size_t maxCount) {
  return listField<int64_t>(file, field, value, minCount, maxCount, "integers",
                            [](std::string_view w) { return parseInt(w); });
}

std::vector<double> doublesField(const std::string& file, const std::string& field,
                                 std::string_view value, std::size_t minCount,
                                 std::size_t maxCount) {
  return listField<double>(file, field, value, minCount, maxCount, "numbers",
                           [](std::string_view w) { return parseDouble(w); });
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) {
    line = text_.substr(pos_);
    pos_ = text_.size();
  } else {
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
  }
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return true;
}

}  // namespace volcast::io
