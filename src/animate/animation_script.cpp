// The JSON movie script (volcast/animation.h): bounded like every JSON input (size, nesting),
// every field checked, unknown keys refused (a typo is an error, not a silent default).
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

#include "volcast/animation.h"
#include "volcast/input_file.h"
#include "volcast/json_limits.h"

namespace volcast {

namespace {

using Json = nlohmann::json;
constexpr uint64_t kMaxScriptBytes = uint64_t(1) << 20;
constexpr std::size_t kMaxKeys = 100000;

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& field, const std::string& expected,
                         const Json& found) const {
    std::string text = found.dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    throwBadInput(source, field, expected, text);
  }
  void onlyKeys(const Json& j, const std::string& field, const std::set<std::string>& keys) const {
    if (!j.is_object()) fail(field.empty() ? "script" : field, "an object", j);
    for (const auto& [k, v] : j.items()) {
      if (!keys.count(k)) {
        std::string names;
        for (const auto& n : keys)
          names += (names.empty() ? "" : ", ") + n;
        fail(field.empty() ? k : field + "." + k, "one of the keys " + names, Json(k));
      }
    }
  }
  double number(const Json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "a number", j);
    const double v = j.get<double>();
    checkFinite(v, ErrorKind::BadInput, source + ": " + field);
    return v;
  }
  const Json& array(const Json& j, const std::string& field, std::size_t lo, std::size_t hi) const {
    if (!j.is_array() || j.size() < lo || j.size() > hi) {
      fail(field,
           lo == hi ? "an array of " + std::to_string(lo)
                    : "an array of " + std::to_string(lo) + " to " + std::to_string(hi),
           j);
    }
    return j;
  }
};

void readTime(const Reader& r, const Json& j, AnimationSpec& s) {
  const std::string where = r.source + ": time";
  if (j.is_array()) {
    r.array(j, "time", 2, 2);
    const double a = r.number(j[0], "time[0]"), b = r.number(j[1], "time[1]");
    checkStepIndex(a, ErrorKind::BadInput, where + "[0]");
    checkStepIndex(b, ErrorKind::BadInput, where + "[1]");
    s.timeRange = std::pair<int64_t, int64_t>{int64_t(a), int64_t(b)};
  } else {
    const double t = r.number(j, "time");
    checkStepIndex(t, ErrorKind::BadInput, where);
    s.time = int64_t(t);
  }
}

void readCamera(const Reader& r, const Json& j, AnimationSpec& s) {
  r.onlyKeys(j, "camera", {"turntable", "keys"});
  if (j.contains("turntable") && j.contains("keys")) {
    r.fail("camera", "a turntable or keys, not both", j);
  }
  if (j.contains("turntable")) {
    const double deg = r.number(j["turntable"], "camera.turntable");
    if (!(std::abs(deg) <= 1e6)) r.fail("camera.turntable", "degrees within 1e6", j["turntable"]);
    s.turntableDegrees = deg;
  }
  if (!j.contains("keys")) return;
  const Json& keys = r.array(j["keys"], "camera.keys", 1, kMaxKeys);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string f = "camera.keys[" + std::to_string(i) + "]";
    const Json& k = r.array(keys[i], f, 3, 4);
    OrbitKey key;
    key.frame = r.number(k[0], f + "[0]");
    key.azimuth = r.number(k[1], f + "[1]");
    key.elevation = r.number(k[2], f + "[2]");
    if (k.size() > 3) key.distance = r.number(k[3], f + "[3]");
    s.orbit.push_back(key);
  }
  checkOrbitKeys(s.orbit, ErrorKind::BadInput, r.source + ": camera.keys");
}

TransferFunction readTf(const Reader& r, const Json& j, const std::string& field) {
  try {
    if (j.is_string()) return TransferFunction::fromSpec(j.get<std::string>());
    if (j.is_object()) return TransferFunction::fromJson(j.dump(), r.source + ": " + field);
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::BadInput) throw;
    throwBadInput(r.source, field, "a TF preset, a TF file or an inline TF", e.what());
  }
  r.fail(field, "a TF preset name, a .json path or an inline TF object", j);
}

void readTfKeys(const Reader& r, const Json& j, AnimationSpec& s) {
  const Json& keys = r.array(j, "tf", 1, kMaxKeys);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string f = "tf[" + std::to_string(i) + "]";
    r.onlyKeys(keys[i], f, {"frame", "tf", "window"});
    if (!keys[i].contains("frame") || !keys[i].contains("tf")) {
      r.fail(f, "an object with \"frame\" and \"tf\"", keys[i]);
    }
    TfKey key;
    key.frame = r.number(keys[i]["frame"], f + ".frame");
    key.tf = readTf(r, keys[i]["tf"], f + ".tf");
    if (keys[i].contains("window")) {
      const Json& w = r.array(keys[i]["window"], f + ".window", 2, 2);
      const double lo = r.number(w[0], f + ".window[0]"), hi = r.number(w[1], f + ".window[1]");
      if (!(hi > lo) || std::abs(lo) > 3e38 || std::abs(hi) > 3e38) {
        r.fail(f + ".window", "[lo, hi] with hi > lo", w);
      }
      key.tf.window = std::pair<float, float>{float(lo), float(hi)};
    }
    s.tfKeys.push_back(std::move(key));
  }
  checkTfKeys(s.tfKeys, ErrorKind::BadInput, r.source + ": tf");
}

}  // namespace

AnimationSpec parseAnimationScript(const std::string& text, const std::string& source) {
  checkJsonNesting(text, source);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    throwBadInput(source, "JSON", "a movie script (JSON)", e.what());
  }
  const Reader r{source};
  r.onlyKeys(j, "", {"frames", "fps", "time", "camera", "tf"});
  AnimationSpec s;
  if (j.contains("frames")) {
    const double n = r.number(j["frames"], "frames");
    checkFrameCount(n, ErrorKind::BadInput, source + ": frames");
    s.frames = int64_t(n);
  }
  if (j.contains("fps")) {
    s.fps = r.number(j["fps"], "fps");
    checkFps(*s.fps, ErrorKind::BadInput, source + ": fps");
  }
  if (j.contains("time")) readTime(r, j["time"], s);
  if (j.contains("camera")) readCamera(r, j["camera"], s);
  if (j.contains("tf")) readTfKeys(r, j["tf"], s);
  return s;
}

AnimationSpec loadAnimationScript(const std::string& path) {
  return parseAnimationScript(readInputFile(path, kMaxScriptBytes, "--script"), path);
}

}  // namespace volcast
