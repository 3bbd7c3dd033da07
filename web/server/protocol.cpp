#include "server/protocol.h"

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "volcast/error.h"
#include "volcast/json_limits.h"

namespace volcast::web {

using nlohmann::json;

namespace {

[[noreturn]] void refuse(const std::string& field, const std::string& expected,
                         const std::string& found) {
  throw Error(ErrorKind::Usage,
              "message: " + field + ": expected " + expected + ", found " + found);
}

std::string shown(const json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

void onlyKeys(const json& obj, const std::string& where, std::initializer_list<const char*> keys) {
  for (const auto& [key, value] : obj.items()) {
    bool known = false;
    for (const char* k : keys)
      known = known || key == k;
    if (!known) {
      std::string list;
      for (const char* k : keys)
        list += std::string(list.empty() ? "" : ", ") + k;
      refuse(where.empty() ? key : where + "." + key, "one of the fields " + list,
             "an unknown field");
    }
  }
}

const json& object(const json& parent, const char* key, const std::string& field) {
  const json& j = parent.at(key);
  if (!j.is_object()) refuse(field, "an object", shown(j));
  return j;
}

float number(const json& j, const std::string& field, double lo, double hi) {
  if (!j.is_number()) refuse(field, "a number", shown(j));
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) {
    refuse(field, "a number in [" + json(lo).dump() + ", " + json(hi).dump() + "]", shown(j));
  }
  return float(v);
}

template <size_t N>
std::array<float, N> numbers(const json& j, const std::string& field, double lo, double hi) {
  if (!j.is_array() || j.size() != N) {
    refuse(field, "an array of " + std::to_string(N) + " numbers", shown(j));
  }
  std::array<float, N> out{};
  for (size_t i = 0; i < N; ++i)
    out[i] = number(j[i], field + "[" + std::to_string(i) + "]", lo, hi);
  return out;
}

bool boolean(const json& j, const std::string& field) {
  if (!j.is_boolean()) refuse(field, "true or false", shown(j));
  return j.get<bool>();
}

void parseCamera(const json& c, StateUpdate& u) {
  onlyKeys(c, "camera", {"azimuth", "elevation", "distance", "pan", "projection", "fov"});
  if (c.contains("azimuth")) {
    // Any turn count is fine; it is kept in [-180, 180).
    const float az = number(c["azimuth"], "camera.azimuth", -1e6, 1e6);
    u.azimuth = float(std::remainder(double(az), 360.0));
  }
  if (c.contains("elevation")) u.elevation = number(c["elevation"], "camera.elevation", -90, 90);
  if (c.contains("distance")) u.distance = number(c["distance"], "camera.distance", 0.05, 50);
  if (c.contains("pan")) u.pan = numbers<2>(c["pan"], "camera.pan", -10, 10);
  if (c.contains("projection")) {
    const json& p = c["projection"];
    if (p == "perspective") {
      u.projection = Projection::Perspective;
    } else if (p == "orthographic") {
      u.projection = Projection::Orthographic;
    } else {
      refuse("camera.projection", "\"perspective\" or \"orthographic\"", shown(p));
    }
  }
  if (c.contains("fov")) u.fov = number(c["fov"], "camera.fov", 5, 120);
}

void parseRender(const json& r, StateUpdate& u) {
  onlyKeys(r, "render", {"mode", "step", "iso", "shading"});
  if (r.contains("mode")) {
    const json& m = r["mode"];
    const auto mode = m.is_string() ? parseRenderMode(m.get<std::string>()) : std::nullopt;
    if (!mode) refuse("render.mode", "\"dvr\", \"mip\" or \"iso\"", shown(m));
    u.mode = *mode;
  }
  if (r.contains("step")) u.step = number(r["step"], "render.step", 0.1, 8);
  if (r.contains("iso")) u.iso = number(r["iso"], "render.iso", -1e30, 1e30);
  if (r.contains("shading")) u.shading = boolean(r["shading"], "render.shading");
}

}  // namespace

ClientMessage parseClientMessage(std::string_view text, const Limits& limits) {
  if (text.size() > limits.maxMessageBytes) {
    refuse("size", "at most " + std::to_string(limits.maxMessageBytes) + " bytes",
           std::to_string(text.size()) + " bytes");
  }
  if (const int depth = jsonNestingDepth(text); depth > limits.maxJsonDepth) {
    refuse("nesting", "at most " + std::to_string(limits.maxJsonDepth) + " levels",
           std::to_string(depth));
  }
  json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) refuse("JSON", "a valid JSON document", "text that does not parse");
  if (!j.is_object()) refuse("message", "a JSON object", j.type_name());
  onlyKeys(j, "", {"type", "seq", "interactive", "camera", "size", "render", "clip", "tf", "time"});
  if (!j.contains("type") || j["type"] != "update") {
    refuse("type", "\"update\"", j.contains("type") ? shown(j["type"]) : "nothing");
  }
  ClientMessage m;
  if (j.contains("seq")) {
    const json& s = j["seq"];
    if (!s.is_number_unsigned() || s.get<uint64_t>() > (uint64_t(1) << 53)) {
      refuse("seq", "a whole number 0 .. 2^53", shown(s));
    }
    m.seq = s.get<uint64_t>();
  }
  if (j.contains("interactive")) m.interactive = boolean(j["interactive"], "interactive");
  StateUpdate& u = m.update;
  if (j.contains("camera")) parseCamera(object(j, "camera", "camera"), u);
  if (j.contains("size")) {
    const json& s = j["size"];
    const auto lo = limits.minSide, hi = limits.maxSide;
    const std::string expected =
        "[w, h], whole numbers in " + std::to_string(lo) + ".." + std::to_string(hi);
    if (!s.is_array() || s.size() != 2 || !s[0].is_number_integer() || !s[1].is_number_integer()) {
      refuse("size", expected, shown(s));
    }
    const int64_t w = s[0].get<int64_t>(), h = s[1].get<int64_t>();
    if (w < lo || w > hi || h < lo || h > hi) refuse("size", expected, shown(s));
    u.size = std::array<int, 2>{int(w), int(h)};
  }
  if (j.contains("render")) parseRender(object(j, "render", "render"), u);
  if (j.contains("clip")) {
    const json& c = object(j, "clip", "clip");
    onlyKeys(c, "clip", {"min", "max"});
    if (c.contains("min")) u.clipMin = numbers<3>(c["min"], "clip.min", 0, 1);
    if (c.contains("max")) u.clipMax = numbers<3>(c["max"], "clip.max", 0, 1);
  }
  if (j.contains("time")) {
    const json& t = j["time"];
    const int64_t steps = limits.timeSteps;
    if (!t.is_number_integer() || t.get<int64_t>() < 0 || t.get<int64_t>() >= steps) {
      refuse("time", "a step 0 .. " + std::to_string(steps - 1), shown(t));
    }
    u.time = t.get<int64_t>();
  }
  if (j.contains("tf")) {
    const json& t = object(j, "tf", "tf");
    if (t.contains("points") && t["points"].is_array() &&
        t["points"].size() > size_t(limits.maxTfPoints)) {
      refuse("tf.points", "at most " + std::to_string(limits.maxTfPoints) + " control points",
             std::to_string(t["points"].size()));
    }
    try {
      u.tf = std::make_shared<const TransferFunction>(TransferFunction::fromJson(t.dump(), "tf"));
    } catch (const Error& e) {
      throw Error(ErrorKind::Usage, std::string("message: ") + e.what());
    }
  }
  return m;
}

namespace {
json stateObject(const ViewState& s) {
  json j;
  j["type"] = "update";
  j["camera"] = {
      {"azimuth", s.azimuth},
      {"elevation", s.elevation},
      {"distance", s.distance},
      {"pan", {s.pan[0], s.pan[1]}},
      {"projection", s.projection == Projection::Orthographic ? "orthographic" : "perspective"},
      {"fov", s.fov}};
  j["size"] = {s.width, s.height};
  j["render"] = {{"mode", std::string(toString(s.mode))}, {"step", s.step}, {"shading", s.shading}};
  if (s.iso) j["render"]["iso"] = *s.iso;
  j["clip"] = {{"min", s.clipMin}, {"max", s.clipMax}};
  if (s.tf) j["tf"] = json::parse(s.tf->toJson());
  j["time"] = s.time;
  return j;
}
}  // namespace

std::string stateJson(const ViewState& s) {
  return stateObject(s).dump();
}

std::string helloJson(const HelloInfo& info) {
  json j;
  j["type"] = "hello";
  j["protocol"] = 1;
  if (info.volume) {
    const Volume& v = *info.volume;
    const Dims d = v.dims();
    const ValueRange r = v.valueRange();
    j["volume"] = {{"name", info.volumeName},
                   {"dims", {d.x, d.y, d.z}},
                   {"type", std::string(toString(v.type()))},
                   {"spacing", v.spacing},
                   {"range", {r.min, r.max}}};
  }
  if (info.histogram) {
    j["histogram"] = {{"range", {info.histogram->lo, info.histogram->hi}},
                      {"counts", info.histogram->counts}};
  }
  json presets = json::array();
  for (const std::string& name : TransferFunction::presetNames()) {
    presets.push_back(json::parse(TransferFunction::preset(name).toJson()));
  }
  j["presets"] = presets;
  if (info.state) j["state"] = stateObject(*info.state);
  j["backend"] = info.backend;
  j["device"] = info.device;
  const Limits& l = info.limits;
  j["limits"] = {{"maxMessageBytes", l.maxMessageBytes},
                 {"maxSide", l.maxSide},
                 {"minSide", l.minSide},
                 {"maxTfPoints", l.maxTfPoints},
                 {"maxMessagesPerSecond", l.maxMessagesPerSecond},
                 {"timeSteps", l.timeSteps}};
  return j.dump();
}

std::string errorJson(const std::string& message, std::optional<uint64_t> seq) {
  json j = {{"type", "error"}, {"message", message}};
  if (seq) j["seq"] = *seq;
  // Bytes that are not UTF-8 (from a client's text) are replaced, never thrown about.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string packFrame(const FrameInfo& f, const std::vector<unsigned char>& image) {
  const json h = {{"frame", f.frame},       {"inputSeq", f.inputSeq}, {"format", f.format},
                  {"width", f.width},       {"height", f.height},     {"final", f.final},
                  {"scale", f.scale},       {"step", f.step},         {"renderMs", f.renderMs},
                  {"encodeMs", f.encodeMs}, {"bytes", image.size()},  {"time", f.time}};
  const std::string header = h.dump();
  const uint32_t n = uint32_t(header.size());
  std::string out;
  out.reserve(4 + header.size() + image.size());
  for (int i = 0; i < 4; ++i)
    out.push_back(char((n >> (8 * i)) & 0xff));
  out += header;
  out.append(reinterpret_cast<const char*>(image.data()), image.size());
  return out;
}

UnpackedFrame unpackFrame(std::string_view m) {
  if (m.size() < 4)
    throw Error(ErrorKind::BadInput, "frame: shorter than its 4-byte header length");
  uint32_t n = 0;
  for (int i = 0; i < 4; ++i)
    n |= uint32_t(uint8_t(m[size_t(i)])) << (8 * i);
  if (n > m.size() - 4) {
    throw Error(ErrorKind::BadInput, "frame: header length " + std::to_string(n) +
                                         " exceeds the message (" + std::to_string(m.size()) +
                                         " bytes)");
  }
  return {std::string(m.substr(4, n)), m.substr(4 + n)};
}

}  // namespace volcast::web
