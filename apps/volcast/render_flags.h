// The flags `render` and `animate` share — one frame's look: TF, window, size, camera, mode,
// step, shading, backend — and what they become (options, TF, renderer, camera). One code path,
// so a movie's frame is the image `render` gives for the same step and camera.
#pragma once

#include <CLI/CLI.hpp>
#include <limits>
#include <memory>
#include <string>

#include "volcast/camera.h"
#include "volcast/render_options.h"
#include "volcast/renderer.h"
#include "volcast/transfer_function.h"

namespace volcast::cli {

struct RenderFlags {
  std::string tf;  // empty: "phantom" for the built-in demo volume, else "ct-soft-bone"
  std::string window, size = "512x512", camera = "30,20", background, light;
  std::string mode = "dvr", backend = "auto", ess = "conservative", cpuPath = "fast";
  std::string essOn = "auto", schedule = "pipelined";  // the GPU pipeline
  int unitTiles = 0, workers = 0;
  double iso = std::numeric_limits<double>::quiet_NaN();
  float step = 0.5f, termination = 0.99f, fov = 30.0f;
  int threads = 0, k = 4;
  bool jitter = false, noShading = false, ortho = false;
  std::string gpuMemoryBudget = "auto";  // out of core (issue 7)
};

void addRenderFlags(CLI::App& cmd, RenderFlags& flags);

// Options from the flags, validated (Usage errors name the flag).
RenderOptions renderOptionsFrom(const RenderFlags& flags);

// --camera AZ,EL[,DIST]
struct OrbitView {
  double azimuth = 30, elevation = 20, distance = 1;
};
OrbitView orbitFrom(const RenderFlags& flags);
Camera cameraFor(const Volume& volume, const RenderFlags& flags, const OrbitView& view);

// --tf (a preset or a JSON file; the default depends on demo) and --window.
TransferFunction transferFunctionFrom(const RenderFlags& flags, bool demo);
// Iso mode: --iso, else the middle of the TF's window on this volume.
void setIsoValue(RenderOptions& options, const RenderFlags& flags, const TransferFunction& tf,
                 const Volume& volume);

// --backend cpu|cuda|auto
Backend backendFrom(const RenderFlags& flags);
std::unique_ptr<Renderer> rendererFrom(const RenderFlags& flags);

}  // namespace volcast::cli
