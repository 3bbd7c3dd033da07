// Expanding a series' inputs (series_inputs.h).
#include "series/series_inputs.h"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "io/readers.h"
#include "volcast/error.h"
#include "volcast/input_file.h"

namespace volcast::series {

namespace fs = std::filesystem;

namespace {

bool isPattern(const std::string& s) {
  return s.find_first_of("*?[") != std::string::npos;
}

void checkCount(const std::string& what, std::size_t n) {
  if (n > kMaxSteps) {
    throwBadInput(what, "steps", "at most " + std::to_string(kMaxSteps), std::to_string(n));
  }
}

std::vector<std::string> globMatches(const std::string& pattern) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  if (rc == 0) out.assign(g.gl_pathv, g.gl_pathv + g.gl_pathc);
  ::globfree(&g);
  if (out.empty()) {
    throwBadInput(pattern, "files", "at least one file matching the pattern", "none");
  }
  checkCount(pattern, out.size());
  std::sort(out.begin(), out.end(), naturalLess);
  return out;
}

// The volume files of a folder by format (by extension; .json and DICOM names left out: sidecars
// and DICOM series folders).
std::map<std::string, std::vector<std::string>> volumeFilesByFormat(const fs::path& folder) {
  std::map<std::string, std::vector<std::string>> byFormat;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.' || !e.is_regular_file(ec)) continue;
    const std::string f = io::formatOfExtension(name);
    if (f.empty() || f == "vtkjs" || f == "dicom") continue;
    byFormat[f].push_back(e.path().string());
  }
  return byFormat;
}

// A folder's numbered files (empty when it holds no volume files by extension: a DICOM
// series). Raw files beside headers of another format are their detached data.
std::vector<std::string> numberedFiles(const std::string& folder) {
  auto byFormat = volumeFilesByFormat(folder);
  if (byFormat.size() > 1) byFormat.erase("raw");
  if (byFormat.empty()) return {};
  if (byFormat.size() > 1) {
    const auto a = byFormat.begin(), b = std::next(a);
    throwBadInput(folder, "files", "numbered volume files of one format",
                  "both " + fs::path(a->second[0]).filename().string() + " (" + a->first +
                      ") and " + fs::path(b->second[0]).filename().string() + " (" + b->first +
                      ")");
  }
  std::vector<std::string> files = std::move(byFormat.begin()->second);
  for (const auto& f : files) {
    const std::string name = fs::path(f).filename().string();
    if (std::none_of(name.begin(), name.end(), [](unsigned char c) { return std::isdigit(c); })) {
      throwBadInput(folder, "file names", "numbered files (step_000.nrrd, step_001.nrrd, ...)",
                    "'" + name + "'");
    }
  }
  checkCount(folder, files.size());
  std::sort(files.begin(), files.end(), naturalLess);
  return files;
}

}  // namespace

bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit((unsigned char)a[i]) && std::isdigit((unsigned char)b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit((unsigned char)a[ie]))
        ++ie;
      while (je < b.size() && std::isdigit((unsigned char)b[je]))
        ++je;
      // Compare as numbers: leading zeros dropped, then length, then digits.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0')
        ++is;
      while (js + 1 < je && b[js] == '0')
        ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j || (a.size() - i == b.size() - j && a < b);
}

SeriesInputs expandSeriesInputs(const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw Error(ErrorKind::Usage, "series: expected at least one file");
  if (inputs.size() > 1) {
    checkCount("series", inputs.size());
    for (const auto& f : inputs)
      requireExistingPath(f, "file");  // a missing step is refused before any is read
    return {"list", inputs};
  }
  const std::string& path = inputs[0];
  std::error_code ec;
  if (isPattern(path) && !fs::exists(path, ec)) return {"glob", globMatches(path)};
  requireExistingPath(path, "file");
  if (fs::is_directory(path, ec) && !fs::exists(fs::path(path) / "index.json", ec)) {
    auto files = numberedFiles(path);
    if (!files.empty()) return {"folder", std::move(files)};
  }
  return {"file", {path}};
}

}  // namespace volcast::series
