// The NRRD header as parsed (before deciding the volume's geometry); exposed for fuzzing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/stored_type.h"
#include "volcast/io.h"

namespace volcast::io {

struct NrrdHeader {
  enum class Encoding { Raw, Gzip, Ascii, Hex };
  int dimension = 0;
  std::vector<int64_t> sizes;
  std::optional<StoredType> type;
  Encoding encoding = Encoding::Raw;
  std::optional<Endian> endian;
  std::vector<double> spacings;
  std::vector<std::optional<std::vector<double>>> spaceDirections;  // nullopt: "none"
  std::optional<std::vector<double>> spaceOrigin;
  std::string space;  // lower case
  int spaceDimension = 0;
  std::vector<std::string> kinds;
  int64_t lineSkip = 0, byteSkip = 0;
  bool detached = false;
  std::vector<std::string> dataFiles;
  std::size_t headerEnd = 0;  // attached data starts here
  bool blankLineFound = false;
};

// Parses the header text (the whole .nhdr, or an attached file's bytes: parsing stops at the
// blank line). Throws BadInput naming the file and field.
NrrdHeader parseNrrdHeader(std::string_view text, const std::string& file);

}  // namespace volcast::io
