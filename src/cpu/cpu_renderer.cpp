#include "cpu/cpu_renderer.h"
#include "volcast/voxel_visit.h"

#include <omp.h>

#include <algorithm>

namespace volcast::cpu {

namespace {

template <class T>
core::DenseGrid<T> gridOf(const Volume& v, const core::FrameParams& f) {
  return core::DenseGrid<T>{v.as<T>(), f.dims, sampleScale(v.type())};
}

template <class Sampler>
CpuFrameResult renderWith(const Sampler& sampler, const core::FrameParams& f,
                          const core::TableClassifier& classify, const core::WorklistView* wl,
                          float* rgba, int threads) {
  const core::TileGeometry& g = f.tiles;
  const int tiles = g.tileCount();
  uint64_t samples = 0;
  int used = 1;
#pragma omp parallel num_threads(threads) reduction(+ : samples)
  {
#pragma omp single
    used = omp_get_num_threads();
#pragma omp for schedule(dynamic, 4)
    for (int tile = 0; tile < tiles; ++tile) {
      const int x0 = (tile % g.tilesX()) * g.tileWidth, y0 = (tile / g.tilesX()) * g.tileHeight;
      const int x1 = std::min(x0 + g.tileWidth, g.imageWidth);
      const int y1 = std::min(y0 + g.tileHeight, g.imageHeight);
      unsigned tileSamples = 0;
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          core::Vec4 c;
          if (wl) {
            const int r = g.regionOf(x, y) - wl->firstRegion;
            const uint32_t b = wl->regionBegin[r], e = wl->regionBegin[r + 1];
            c = core::renderPixelFromSegments(sampler, classify, f, x, y, wl->segments + b,
                                              int(e - b), &tileSamples);
          } else {
            c = core::renderPixelNoSkip(sampler, classify, f, x, y, &tileSamples);
          }
          float* p = rgba + (size_t(y) * g.imageWidth + x) * 4;
          p[0] = c.x;
          p[1] = c.y;
          p[2] = c.z;
          p[3] = c.w;
        }
      }
      samples += tileSamples;
    }
  }
  return CpuFrameResult{samples, uint64_t(g.imageWidth) * g.imageHeight, 0, used};
}

}  // namespace

CpuFrameResult renderFrame(const Volume& volume, const core::FrameParams& frame,
                           const core::Vec4* table, int tableSize,
                           const core::WorklistView* worklist, float* rgba, int threads) {
  const int n = threads > 0 ? threads : omp_get_num_procs();
  const core::TableClassifier classify{table, tableSize};
  return visitVoxelType(volume.type(), [&](auto tag) {
    return renderWith(gridOf<decltype(tag)>(volume, frame), frame, classify, worklist, rgba, n);
  });
}

}  // namespace volcast::cpu
