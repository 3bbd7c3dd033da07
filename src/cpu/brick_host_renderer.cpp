#include "cpu/brick_host_renderer.h"

#include <omp.h>

#include <algorithm>
#include <string>

#include "accel/opacity_range_table.h"
#include "core/brick_march.h"
#include "core/brick_pack.h"
#include "volcast/error.h"
#include "volcast/voxel_visit.h"

namespace volcast::cpu {

using namespace accel;  // the bricked path's plan, scheduler and octree

HostBrickTarget::HostBrickTarget(const Volume& volume, const core::BrickLayout& layout,
                                 uint32_t slots, const std::vector<float>& constants, int threads)
    : volume_(&volume),
      layout_(layout),
      slots_(slots),
      constants_(constants),
      threads_(threads > 0 ? threads : omp_get_max_threads()) {
  if (constants_.size() != layout_.brickCount()) {
    throw Error(ErrorKind::Runtime, "host brick pool: constants for " +
                                        std::to_string(constants_.size()) + " bricks, expected " +
                                        std::to_string(layout_.brickCount()));
  }
  pool_.resize(size_t(slots) * layout_.storedVoxels() * voxelSize(volume.type()));
  requested_.assign(layout_.brickCount(), 0);
}

void HostBrickTarget::beginFrame(const core::FrameParams& frame, const core::Vec4* table,
                                 int tableSize, const core::WorklistView* worklist) {
  frame_ = frame;
  table_ = table;
  tableSize_ = tableSize;
  worklist_ = worklist;
  const size_t pixels = size_t(frame.tiles.imageWidth) * size_t(frame.tiles.imageHeight);
  states_.assign(pixels, core::RayState{});
  image_.assign(pixels * 4, 0.0f);
  firstPass_ = true;
  samples_ = 0;
}

void HostBrickTarget::upload(uint64_t, std::span<const BrickUpload> bricks, uint64_t) {
  const size_t vs = voxelSize(volume_->type());
  const size_t slotBytes = size_t(layout_.storedVoxels()) * vs;
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int64_t i = 0; i < int64_t(bricks.size()); ++i) {
    const BrickUpload u = bricks[size_t(i)];
    core::packBrick(volume_->data(), vs, layout_, u.brick,
                    pool_.data() + size_t(u.slot) * slotBytes);
  }
  uploadedBricks_ += bricks.size();
}

template <class T>
void HostBrickTarget::runPass(std::span<const uint32_t> entries) {
  core::LinearBrickPool<T> pool;
  pool.voxels = reinterpret_cast<const T*>(pool_.data());
  pool.entries = entries.data();
  pool.constants = constants_.data();
  pool.layout = layout_;
  pool.scale = sampleScale(volume_->type());
  const core::TableClassifier classify{table_, tableSize_};
  const core::FrameParams& f = frame_;
  const core::TileGeometry& g = f.tiles;
  const int width = g.imageWidth, height = g.imageHeight;
  std::fill(requested_.begin(), requested_.end(), uint8_t(0));
  uint64_t unfinished = 0, samples = 0;
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1) reduction(+ : unfinished, samples)
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t pix = size_t(y) * width + x;
      core::RayState& st = states_[pix];
      if (st.done) continue;
      const core::RaySegment* segs = nullptr;
      int count = 0;
      if (worklist_) {
        const int r = g.regionOf(x, y) - worklist_->firstRegion;
        const uint32_t b = worklist_->regionBegin[r], e = worklist_->regionBegin[r + 1];
        segs = worklist_->segments + b;
        count = int(e - b);
      }
      uint32_t blocked = 0;
      if (core::renderPixelBrickedPass(pool, classify, f, x, y, segs, count, st, &blocked)) {
        const core::Vec4 c = core::finishRay(classify, f.march, st, f.background);
        float* p = image_.data() + pix * 4;
        p[0] = c.x;
        p[1] = c.y;
        p[2] = c.z;
        p[3] = c.w;
        samples += st.samples;
      } else {
        ++unfinished;
        // Racy writes of the same value: benign, but keep them well defined.
#pragma omp atomic write
        requested_[blocked] = uint8_t(1);
      }
    }
  }
  samples_ += samples;
  last_ = PassOutcome{};
  last_.unfinished = unfinished;
  if (unfinished) {
    for (uint32_t b = 0; b < uint32_t(requested_.size()); ++b) {
      if (requested_[b]) last_.requested.push_back(b);
    }
  }
}

void HostBrickTarget::launchPass(uint64_t, std::span<const uint32_t> entries) {
  if (entries.size() != layout_.brickCount()) {
    throw Error(ErrorKind::Runtime, "host brick pass: " + std::to_string(entries.size()) +
                                        " entries for " + std::to_string(layout_.brickCount()) +
                                        " bricks");
  }
  for (const uint32_t e : entries) {
    if (e < core::kBrickConstant && e >= slots_) {
      throw Error(ErrorKind::Runtime, "host brick pass: entry names slot " + std::to_string(e) +
                                          " of " + std::to_string(slots_));
    }
  }
  if (firstPass_) {
    std::fill(states_.begin(), states_.end(), core::RayState{});
    firstPass_ = false;
  }
  return visitVoxelType(volume_->type(), [&](auto tag) { return runPass<decltype(tag)>(entries); });
}

PassOutcome HostBrickTarget::finishPass(uint64_t) {
  return last_;
}

void HostBrickTarget::endFrame(float* rgba) const {
  std::copy(image_.begin(), image_.end(), rgba);
}

HostBrickedRenderer::HostBrickedRenderer(std::shared_ptr<const Volume> volume, int brickSize,
                                         uint32_t slots, BrickSchedulerOptions options, int threads,
                                         int apron)
    : volume_(std::move(volume)), slots_(slots), threads_(threads), options_(options) {
  if (!volume_ || volume_->empty()) throw Error(ErrorKind::Usage, "bricked renderer: no volume");
  const int shift = brickShiftOf(brickSize);
  if (shift < 0) {
    throw Error(ErrorKind::Usage,
                "bricked renderer: brick size: expected a power of two in "
                "2..1024, found " +
                    std::to_string(brickSize));
  }
  const Dims d = volume_->dims();
  layout_ = core::makeBrickLayout(core::Int3{int(d.x), int(d.y), int(d.z)}, shift, apron);
  octree_ = MinMaxOctree::build(*volume_, brickSize, threads);
  ranges_ = BrickRanges::fromOctree(octree_, layout_);
  target_ =
      std::make_unique<HostBrickTarget>(*volume_, layout_, slots_, ranges_.constants, threads_);
  scheduler_ = BrickScheduler(slots_, layout_.brickCount(), options_);
}

HostBrickedFrame HostBrickedRenderer::render(const core::FrameParams& frame,
                                             const std::vector<core::Vec4>& table,
                                             const core::WorklistView* worklist, float* rgba) {
  HostBrickedFrame out;
  const int need = core::apronNeeded(frame.march);
  if (need > layout_.apron) {
    // A wider apron changes every stored brick: a new pool, nothing resident.
    layout_.apron = need;
    target_ =
        std::make_unique<HostBrickTarget>(*volume_, layout_, slots_, ranges_.constants, threads_);
    scheduler_.invalidate();
    out.apronGrown = true;
  }
  out.apron = layout_.apron;
  const OpacityRangeTable ranges = OpacityRangeTable::build(table.data(), int(table.size()),
                                                            frame.march, octree_.finiteMagnitude());
  out.needs = planBrickNeeds(layout_, ranges_, ranges, frame, threads_);
  target_->beginFrame(frame, table.data(), int(table.size()), worklist);
  out.stats = scheduler_.renderFrame(*target_, out.needs);
  target_->endFrame(rgba);
  out.samples = target_->frameSamples();
  return out;
}

}  // namespace volcast::cpu
