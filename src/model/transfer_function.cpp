#include "volcast/transfer_function.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "model/json_document.h"
#include "model/tf_presets.h"
#include "volcast/error.h"
#include "volcast/input_file.h"
#include "volcast/json_limits.h"
#include "volcast/output_file.h"

namespace volcast {

namespace {
constexpr uint64_t kMaxTfFileBytes = uint64_t(16) << 20;  // a TF is a few hundred bytes

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void validatePoints(const std::vector<ControlPoint>& pts,
                    const std::optional<std::pair<float, float>>& window,
                    const std::string& source) {
  if (pts.empty()) throwBadInput(source, "points", "at least one control point", "none");
  for (size_t i = 0; i < pts.size(); ++i) {
    const ControlPoint& p = pts[i];
    const std::string field = "points[" + std::to_string(i) + "]";
    for (float c : {p.x, p.r, p.g, p.b, p.a}) {
      if (!std::isfinite(c) || c < 0.0f || c > 1.0f) {
        throwBadInput(source, field, "x, r, g, b, a within [0, 1]", num(c));
      }
    }
    if (i > 0 && !(p.x > pts[i - 1].x)) {
      throwBadInput(source, field + ".x",
                    "strictly greater than the previous point's " + num(pts[i - 1].x) +
                        " (sorted, no duplicates)",
                    num(p.x));
    }
  }
  if (window) {
    const auto [lo, hi] = *window;
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
      std::string found = "[";  // appended, not "[" + ...: GCC 12's -Wrestrict false positive
      found += num(lo) + ", " + num(hi) + "]";
      throwBadInput(source, "window", "[lo, hi] finite with hi > lo", found);
    }
  }
}
}  // namespace

TransferFunction::TransferFunction(std::vector<ControlPoint> points,
                                   std::optional<std::pair<float, float>> win, std::string name)
    : window(win), points_(std::move(points)), name_(std::move(name)) {
  validatePoints(points_, window, "transfer function '" + name_ + "'");
}

std::pair<float, float> TransferFunction::resolveWindow(const Volume& v) const {
  if (window) return *window;
  const ValueRange r = v.valueRange();
  float lo = float(r.min), hi = float(r.max);
  if (!(hi > lo)) hi = lo + 1.0f;  // a constant volume still gets a usable window
  return {lo, hi};
}

ControlPoint TransferFunction::evaluate(float x) const {
  if (points_.empty()) return {};
  if (x <= points_.front().x) return points_.front();
  if (x >= points_.back().x) return points_.back();
  size_t i = 1;
  while (points_[i].x < x)
    ++i;
  const ControlPoint& a = points_[i - 1];
  const ControlPoint& b = points_[i];
  const float f = (x - a.x) / (b.x - a.x);
  auto mix = [f](float u, float w) { return u + (w - u) * f; };
  return {x, mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), mix(a.a, b.a)};
}

TransferFunction TransferFunction::fromJson(const std::string& text, const std::string& source) {
  nlohmann::json j = parseJsonDocument(text, source, "a valid JSON document");
  if (!j.is_object()) throwBadInput(source, "document", "a JSON object", j.type_name());
  std::optional<std::pair<float, float>> window;
  if (j.contains("window") && !j["window"].is_null()) {
    const auto& w = j["window"];
    if (!w.is_array() || w.size() != 2 || !w[0].is_number() || !w[1].is_number()) {
      throwBadInput(source, "window", "[lo, hi] (two numbers)", w.dump());
    }
    window = std::pair<float, float>{w[0].get<float>(), w[1].get<float>()};
  }
  if (!j.contains("points") || !j["points"].is_array()) {
    throwBadInput(source, "points", "an array of [x, r, g, b, a]",
                  j.contains("points") ? j["points"].type_name() : "nothing");
  }
  std::vector<ControlPoint> pts;
  size_t i = 0;
  for (const auto& p : j["points"]) {
    const std::string field = "points[" + std::to_string(i++) + "]";
    if (!p.is_array() || p.size() != 5) {
      throwBadInput(source, field, "[x, r, g, b, a] (five numbers)", p.dump());
    }
    for (const auto& c : p) {
      if (!c.is_number()) throwBadInput(source, field, "numbers", p.dump());
    }
    pts.push_back({p[0].get<float>(), p[1].get<float>(), p[2].get<float>(), p[3].get<float>(),
                   p[4].get<float>()});
  }
  validatePoints(pts, window, source);
  std::string name = "custom";  // absent or null; anything else but a string is refused
  if (j.contains("name") && !j["name"].is_null()) {
    if (!j["name"].is_string()) throwBadInput(source, "name", "a string", j["name"].dump());
    name = j["name"].get<std::string>();
  }
  TransferFunction tf;
  tf.points_ = std::move(pts);
  tf.window = window;
  tf.name_ = name;
  return tf;
}

TransferFunction TransferFunction::load(const std::string& path) {
  return fromJson(readInputFile(path, kMaxTfFileBytes, "--tf file"), path);
}

std::string TransferFunction::toJson() const {
  nlohmann::json j;
  j["name"] = name_;
  if (window) j["window"] = {window->first, window->second};
  j["points"] = nlohmann::json::array();
  for (const ControlPoint& p : points_)
    j["points"].push_back({p.x, p.r, p.g, p.b, p.a});
  return j.dump(2);
}

void TransferFunction::save(const std::string& path) const {
  writeFileAtomically(path, toJson() + "\n", "TF file");
}

TransferFunction TransferFunction::fromSpec(const std::string& spec) {
  for (const std::string& n : presetNames()) {
    if (n == spec) return preset(spec);
  }
  const bool looksLikeJson = spec.size() > 5 && spec.substr(spec.size() - 5) == ".json";
  std::error_code ec;  // anything at that path (a folder, a device, a link loop) is a file to
                       // load, refused there with what it is
  if (looksLikeJson || std::filesystem::exists(std::filesystem::symlink_status(spec, ec))) {
    return load(spec);
  }
  throw Error(ErrorKind::Usage, "--tf: expected a preset (" + presetNameList() +
                                    ") or a .json file, found '" + spec + "'");
}

}  // namespace volcast
