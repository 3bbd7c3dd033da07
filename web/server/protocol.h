// The messages between the page and the server.
//
// Client -> server, JSON text, every section and field optional:
//   {"type": "update", "seq": 12, "interactive": true,
//    "camera": {"azimuth": 30, "elevation": 20, "distance": 1, "pan": [0, 0],
//               "projection": "perspective" | "orthographic", "fov": 30},
//    "size": [w, h],
//    "render": {"mode": "dvr" | "mip" | "iso", "step": 0.5, "iso": 120, "shading": true},
//    "clip": {"min": [0, 0, 0], "max": [1, 1, 1]},
//    "tf": {TF JSON, the CLI's --tf format},
//    "time": 3}  (a series' step, 0 .. limits.timeSteps - 1)
// Server -> client: JSON text ({"type": "hello" | "error", ...}) and binary frames: a 4-byte
// little-endian header length N, N bytes of JSON header (FrameInfo), then the JPEG or PNG.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/histogram.h"
#include "server/limits.h"
#include "server/view_state.h"

namespace volcast::web {

struct ClientMessage {
  uint64_t seq = 0;          // the client's input counter, echoed in the frames that show it
  bool interactive = false;  // part of a continuous gesture: coarse frames until it rests
  StateUpdate update;
};

// Parses and checks a client message against the limits. Throws Error(Usage) whose message
// names the field, the expected and the found value; nothing is half-applied.
ClientMessage parseClientMessage(std::string_view text, const Limits& limits);

struct HelloInfo {
  const Volume* volume = nullptr;
  std::string volumeName;
  const Histogram* histogram = nullptr;
  const ViewState* state = nullptr;
  std::string backend, device;
  Limits limits;
};
std::string helloJson(const HelloInfo& info);
std::string errorJson(const std::string& message, std::optional<uint64_t> seq = std::nullopt);
// The state as an update message (what the page starts from).
std::string stateJson(const ViewState& state);

struct FrameInfo {
  uint64_t frame = 0;     // per-client frame counter
  uint64_t inputSeq = 0;  // the newest client seq this frame reflects
  std::string format;     // "jpeg" or "png"
  int width = 0, height = 0;
  bool final = false;  // full quality (the view rests)
  int scale = 1;       // coarse frames: image size divided by this
  float step = 0;      // the step it was rendered with
  int64_t time = 0;    // the series step it shows
  double renderMs = 0, encodeMs = 0;
};
std::string packFrame(const FrameInfo& info, const std::vector<unsigned char>& image);
// The inverse (tests and the scripted client): header JSON and image bytes; throws on junk.
struct UnpackedFrame {
  std::string header;
  std::string_view image;
};
UnpackedFrame unpackFrame(std::string_view message);

}  // namespace volcast::web
