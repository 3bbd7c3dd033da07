// From what the user named to the files of a series: a list as given, a glob pattern's matches
// or a folder's numbered volume files (both in natural order), or one file.
#pragma once

#include <string>
#include <vector>

namespace volcast::series {

constexpr std::size_t kMaxSteps = 1000000;

struct SeriesInputs {
  std::string kind;                // "list", "glob", "folder", or "file" (one path, read as is)
  std::vector<std::string> files;  // one per step ("file": the path)
};

// Throws BadInput naming the path for a missing file, a pattern matching nothing, a folder of
// volume files without numbers or of two formats, or more than kMaxSteps steps.
SeriesInputs expandSeriesInputs(const std::vector<std::string>& inputs);

// Natural order: runs of digits compare as numbers ("step_2" < "step_10").
bool naturalLess(const std::string& a, const std::string& b);

}  // namespace volcast::series
