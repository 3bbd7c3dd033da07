// Instantiations of the render kernel for the texture (fast) path.
#include "cuda/render_launch.h"

namespace volcast::cuda {

namespace {

template <class Classifier, bool kWorklist, bool kCount>
void launchOne(const core::FrameParams& f, TextureSampler s, const Classifier& c,
               const RenderLaunch& l) {
  renderTilesKernel<TextureSampler, Classifier, kWorklist, kCount>
      <<<l.tileCount, l.blockThreads, size_t(l.layout.bytes()), l.stream>>>(
          f, s, c, l.worklist, l.layout, l.out, l.counters, l.firstTile);
  VOLCAST_CUDA_CHECK_LAUNCH("renderTilesKernel<texture>");
}

template <class Classifier>
void launchWith(const core::FrameParams& f, TextureSampler s, const Classifier& c, bool count,
                const RenderLaunch& l) {
  if (l.useWorklist) {
    count ? launchOne<Classifier, true, true>(f, s, c, l)
          : launchOne<Classifier, true, false>(f, s, c, l);
  } else {
    count ? launchOne<Classifier, false, true>(f, s, c, l)
          : launchOne<Classifier, false, false>(f, s, c, l);
  }
}

template <class Classifier, bool kWorklist, bool kCount>
cudaFuncAttributes attributesOf() {
  cudaFuncAttributes a{};
  VOLCAST_CUDA_CHECK(
      cudaFuncGetAttributes(&a, renderTilesKernel<TextureSampler, Classifier, kWorklist, kCount>));
  return a;
}

template <class Classifier>
cudaFuncAttributes attributesWith(bool worklist, bool count) {
  if (worklist) {
    return count ? attributesOf<Classifier, true, true>() : attributesOf<Classifier, true, false>();
  }
  return count ? attributesOf<Classifier, false, true>() : attributesOf<Classifier, false, false>();
}

}  // namespace

void launchTextureKernel(const core::FrameParams& f, TextureSampler sampler, TablePath tablePath,
                         const SharedTable& table, TextureClassifier tableTexture,
                         bool countFetches, const RenderLaunch& launch) {
  if (tablePath == TablePath::Texture) {
    launchWith(f, sampler, tableTexture, countFetches, launch);
  } else {
    launchWith(f, sampler, table, countFetches, launch);
  }
}

cudaFuncAttributes textureKernelAttributes(TablePath tablePath, bool worklist, bool countFetches) {
  return tablePath == TablePath::Texture ? attributesWith<TextureClassifier>(worklist, countFetches)
                                         : attributesWith<SharedTable>(worklist, countFetches);
}

}  // namespace volcast::cuda
