// Instantiations of the bricked pass kernel for the texture path (the atlas, hardware trilinear).
#include "cuda/brick_kernel.cuh"

namespace volcast::cuda {

namespace {

template <class Classifier, bool kWorklist>
void launchOne(const core::FrameParams& f, const TextureBrickPool& pool, const Classifier& c,
               const BrickPassArgs& a) {
  brickPassKernel<TextureBrickPool, Classifier, kWorklist>
      <<<a.tileCount, a.blockThreads, size_t(a.sharedBytes), a.stream>>>(
          f, pool, c, a.worklist, a.states, a.out, a.requested, a.counters, a.firstPass);
  VOLCAST_CUDA_CHECK_LAUNCH("brickPassKernel<texture>");
}

template <class Classifier>
void launchWith(const core::FrameParams& f, const TextureBrickPool& pool, const Classifier& c,
                const BrickPassArgs& a) {
  a.useWorklist ? launchOne<Classifier, true>(f, pool, c, a)
                : launchOne<Classifier, false>(f, pool, c, a);
}

}  // namespace

void launchBrickPassTexture(const core::FrameParams& f, const TextureBrickPool& pool,
                            const SharedTable& shared, const GlobalTable& global, bool useShared,
                            const BrickPassArgs& args) {
  if (args.tileCount <= 0) return;
  if (useShared) {
    launchWith(f, pool, shared, args);
  } else {
    launchWith(f, pool, global, args);
  }
}

}  // namespace volcast::cuda
