// Renders a volume file to a PNG on every rank of an MPI job through libvolcast
// (docs/distributed.md): `mpirun -np 4 render_distributed VOLUME OUT.png`. Each rank renders its
// brick of the volume (raw and NRRD files are read in ranges); IceT composites onto rank 0.
#include <volcast/distributed.h>
#include <volcast/error.h>
#include <volcast/io.h>

#include <cstdio>

int main(int argc, char** argv) try {
  if (argc != 3) return std::fprintf(stderr, "usage: render_distributed VOLUME OUT.png\n"), 1;
  const volcast::MpiSession mpi;   // MPI_Init .. MPI_Finalize; every call below is collective
  volcast::RenderOptions options;  // 512x512, DVR, as render_file
  auto volume = std::make_shared<volcast::DistributedVolume>(volcast::distributeVolume(
      mpi, volcast::fileReaders(argv[1], {}), volcast::ghostLayersFor(options)));
  volcast::DistributedRenderer renderer(mpi, volcast::Backend::Cpu);
  renderer.setVolume(volume);
  const auto camera = volcast::Camera::orbit(volume->wholeGeometry(), 30, 20);
  const auto tf = volcast::TransferFunction::preset("ct-soft-bone");
  const volcast::Image image = renderer.render(camera, tf, options);  // empty off rank 0
  if (mpi.rank() == 0) volcast::writePng(argv[2], image);
} catch (const volcast::Error& e) {
  std::fprintf(stderr, "render_distributed: %s\n", e.what());
  return volcast::exitCodeFor(e.kind());
}
