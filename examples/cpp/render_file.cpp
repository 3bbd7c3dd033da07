// Renders a volume file to a PNG through libvolcast: the README's example of find_package(volcast).
#include <volcast/error.h>
#include <volcast/io.h>
#include <volcast/renderer.h>
#include <cstdio>

int main(int argc, char** argv) try {
  if (argc != 3) return std::fprintf(stderr, "usage: render_file VOLUME OUT.png\n"), 1;
  auto volume = std::make_shared<volcast::Volume>(volcast::loadVolume(argv[1]));
  auto renderer = volcast::Renderer::create(volcast::Backend::Auto);  // CUDA if present
  renderer->setVolume(volume);
  volcast::RenderOptions options;  // 512x512, DVR; options.ess = EssMode::Conservative skips
  const auto camera = volcast::Camera::orbit(*volume, 30, 20);  // azimuth, elevation (degrees)
  const auto tf = volcast::TransferFunction::preset("ct-soft-bone");
  volcast::writePng(argv[2], renderer->render(camera, tf, options));
} catch (const volcast::Error& e) {
  std::fprintf(stderr, "render_file: %s\n", e.what());
  return volcast::exitCodeFor(e.kind());
}
