#include "volcast/render_options.h"

#include <cmath>
#include <string>
#include <utility>

#include "model/enum_names.h"
#include "volcast/error.h"

namespace volcast {

namespace {

constexpr EnumName<RenderMode> kRenderModes[] = {
    {RenderMode::Dvr, "dvr"}, {RenderMode::Mip, "mip"}, {RenderMode::Iso, "iso"}};
constexpr EnumName<EssMode> kEssModes[] = {{EssMode::None, "none"},
                                           {EssMode::Corners, "corners"},
                                           {EssMode::Conservative, "conservative"}};
constexpr EnumName<CpuPath> kCpuPaths[] = {{CpuPath::Fast, "fast"},
                                           {CpuPath::Reference, "reference"}};

[[noreturn]] void bad(const std::string& field, const std::string& expected, double found) {
  std::string f = std::to_string(found);
  throw Error(ErrorKind::Usage,
              "render options: " + field + ": expected " + expected + ", found " + f);
}
}  // namespace

void RenderOptions::validate() const {
  if (width < 1 || width > kMaxImageSide) bad("width", "1..16384", width);
  if (height < 1 || height > kMaxImageSide) bad("height", "1..16384", height);
  if (!(stepVoxels >= 0.01f && stepVoxels <= 64.0f)) bad("step", "0.01..64 voxels", stepVoxels);
  if (!(terminationAlpha > 0.0f && terminationAlpha <= 1.0f)) {
    bad("termination", "in (0, 1]", terminationAlpha);
  }
  if (!std::isfinite(isoValue)) bad("iso", "a finite value", isoValue);
  for (float c : background) {
    if (!(c >= 0.0f && c <= 1.0f)) bad("background", "components in [0, 1]", c);
  }
  if (regionSize < 1 || regionSize > 64) bad("region size k", "1..64", regionSize);
  if (tileWidth < 1 || tileWidth > 256) bad("tile width", "1..256", tileWidth);
  if (tileHeight < 1 || tileHeight > 256) bad("tile height", "1..256", tileHeight);
  if (threads < 0 || threads > 1024) bad("threads", "0 (all) .. 1024", threads);
  if (tableSize < 2 || tableSize > 65536) bad("table size", "2..65536", tableSize);
  if (!(shininess >= 1.0f && shininess <= 1024.0f)) bad("shininess", "1..1024", shininess);
  const std::pair<const char*, float> terms[] = {
      {"ambient", ambient}, {"diffuse", diffuse}, {"specular", specular}};
  for (const auto& [name, k] : terms) {
    if (!(k >= 0.0f && k <= 10.0f)) bad(name, "0..10", k);
  }
  if (lightDirection) {
    const auto& l = *lightDirection;
    const float len2 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
    if (!std::isfinite(len2) || !(len2 > 0.0f)) bad("light direction", "a non-zero vector", len2);
  }
  for (int i = 0; i < 3; ++i) {
    const std::string axis = std::string("clip ") + "xyz"[i];
    if (!(clipMin[i] >= 0.0f && clipMin[i] <= 1.0f)) bad(axis + " min", "in [0, 1]", clipMin[i]);
    if (!(clipMax[i] >= 0.0f && clipMax[i] <= 1.0f)) bad(axis + " max", "in [0, 1]", clipMax[i]);
    if (!(clipMin[i] < clipMax[i])) {
      bad(axis + " max", "greater than the min " + std::to_string(clipMin[i]), clipMax[i]);
    }
  }
  streaming.validate();
}

std::string_view toString(RenderMode m) noexcept {
  return nameOf(kRenderModes, m);
}

std::string_view toString(EssMode m) noexcept {
  return nameOf(kEssModes, m);
}

std::string_view toString(CpuPath p) noexcept {
  return nameOf(kCpuPaths, p);
}

std::optional<RenderMode> parseRenderMode(std::string_view s) noexcept {
  return valueNamed(kRenderModes, s);
}

std::optional<EssMode> parseEssMode(std::string_view s) noexcept {
  return valueNamed(kEssModes, s);
}

std::optional<CpuPath> parseCpuPath(std::string_view s) noexcept {
  return valueNamed(kCpuPaths, s);
}

}  // namespace volcast
