// Small parsing helpers for text headers (NRRD, MetaImage, VTK, SLC): every failure is a
// BadInput error naming the file and the field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace volcast::io {

// A file's bytes read in place as text (headers are parsed where they lie, never copied).
inline std::string_view asText(std::span<const std::byte> bytes) noexcept {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

std::string_view trim(std::string_view s) noexcept;
std::string toLower(std::string_view s);
bool startsWith(std::string_view s, std::string_view prefix) noexcept;
bool iequals(std::string_view a, std::string_view b) noexcept;
// Splits on runs of spaces and tabs.
std::vector<std::string_view> splitWords(std::string_view s);
// A short, printable quote of untrusted text for messages ("'abc...'").
std::string quote(std::string_view s, std::size_t maxChars = 40);

std::optional<int64_t> parseInt(std::string_view s) noexcept;
std::optional<double> parseDouble(std::string_view s) noexcept;  // accepts nan, inf

// Whole-field parsers: throw "file: field: expected ..., found '...'".
int64_t intField(const std::string& file, const std::string& field, std::string_view value);
double doubleField(const std::string& file, const std::string& field, std::string_view value);
// Exactly `count` numbers (or between minCount and maxCount when maxCount > count).
std::vector<int64_t> intsField(const std::string& file, const std::string& field,
                               std::string_view value, std::size_t minCount, std::size_t maxCount);
std::vector<double> doublesField(const std::string& file, const std::string& field,
                                 std::string_view value, std::size_t minCount,
                                 std::size_t maxCount);

// Splits text into lines (\n, \r\n); the line view excludes the terminator.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line);
  std::size_t offset() const noexcept { return pos_; }  // just past the last line's terminator
  bool done() const noexcept { return pos_ >= text_.size(); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace volcast::io
