// The bricked volume on the GPU: pool allocation, uploads, passes, frame buffers. Every CUDA
// call is checked; every allocation is preceded by a check of free memory.
#include "cuda/brick_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "core/brick_pack.h"
#include "cuda/brick_kernel.cuh"
#include "cuda/device_buffer.h"
#include "cuda/device_texture.h"
#include "cuda/host_clock.h"
#include "volcast/error.h"

namespace volcast::cuda {

namespace {

class SurfaceObject {
 public:
  SurfaceObject() = default;
  SurfaceObject(const SurfaceObject&) = delete;
  SurfaceObject& operator=(const SurfaceObject&) = delete;
  ~SurfaceObject() { reset(); }
  void create(cudaArray_t a) {
    reset();
    const cudaResourceDesc res = arrayResource(a);
    VOLCAST_CUDA_CHECK(cudaCreateSurfaceObject(&s_, &res));
  }
  void reset() noexcept {
    if (s_) (void)cudaDestroySurfaceObject(s_);
    s_ = 0;
  }
  cudaSurfaceObject_t get() const noexcept { return s_; }

 private:
  cudaSurfaceObject_t s_ = 0;
};

// Packed bricks (S^3 voxels each, in batch order) into their slots.
template <class T>
__global__ void scatterToAtlas(const T* __restrict__ src, const uint32_t* __restrict__ slots, int s,
                               int slotsX, int slotsY, cudaSurfaceObject_t surf) {
  const uint32_t brick = blockIdx.y;
  const uint32_t slot = slots[brick];
  const int ox = int(slot % uint32_t(slotsX)) * s;
  const int oy = int((slot / uint32_t(slotsX)) % uint32_t(slotsY)) * s;
  const int oz = int(slot / (uint32_t(slotsX) * uint32_t(slotsY))) * s;
  const uint32_t n = uint32_t(s) * uint32_t(s) * uint32_t(s);
  const T* b = src + size_t(brick) * n;
  for (uint32_t i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += gridDim.x * blockDim.x) {
    const int x = int(i % uint32_t(s)), y = int((i / uint32_t(s)) % uint32_t(s)),
              z = int(i / (uint32_t(s) * uint32_t(s)));
    surf3Dwrite(b[i], surf, int((ox + x) * sizeof(T)), oy + y, oz + z);
  }
}

template <class T>
__global__ void scatterToLinear(const T* __restrict__ src, const uint32_t* __restrict__ slots,
                                uint32_t n, T* __restrict__ pool) {
  const uint32_t brick = blockIdx.y;
  const T* b = src + size_t(brick) * n;
  T* d = pool + size_t(slots[brick]) * n;
  for (uint32_t i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += gridDim.x * blockDim.x)
    d[i] = b[i];
}

// Slots per atlas axis: near-cubic, each axis within the 3D texture limit, at most `slots`.
core::Int3 atlasGrid(uint32_t slots, int stored, const int maxTexture[3]) {
  const auto perAxis = [&](int a) { return std::max(1, maxTexture[a] / stored); };
  int x = std::max(1, int(std::floor(std::cbrt(double(slots)))));
  x = std::min(x, perAxis(0));
  int y = std::max(1, int(std::floor(std::sqrt(double(slots) / x))));
  y = std::min(y, perAxis(1));
  int z =
      int(std::min<uint64_t>(uint64_t(slots) / (uint64_t(x) * uint64_t(y)), uint64_t(perAxis(2))));
  return core::Int3{x, y, std::max(z, 1)};
}

struct TicketEvent {
  uint64_t ticket = 0;
  bool timed = true;  // passes: its kernel time was added to the frame's
  Event start, stop;
};

}  // namespace

uint64_t brickSlotBytes(const core::BrickLayout& layout, VoxelKind type) {
  return uint64_t(layout.storedVoxels()) * voxelBytes(type);
}

uint64_t brickPoolDeviceBytes(const core::BrickLayout& layout, VoxelKind type, uint32_t slots,
                              std::size_t stagingBytes) {
  const uint64_t bricks = layout.brickCount();
  return uint64_t(slots) * brickSlotBytes(layout, type) + bricks * (4 + 4 + 1) +
         2 * uint64_t(stagingBytes);
}

struct BrickRenderer::Impl {
  DeviceInfo info;
  BrickPoolSpec spec;
  std::vector<float> constantsHost;
  bool ready = false;
  core::Int3 grid{1, 1, 1};
  std::size_t slotBytes = 0;

  // The pool: the atlas (texture path) or linear slots (strict path).
  CudaArray atlas;
  TextureObject atlasTexture;
  SurfaceObject atlasSurface;
  DeviceBuffer<std::byte> linearPool;

  DeviceBuffer<uint32_t> entries;
  DeviceBuffer<float> constants;
  DeviceBuffer<uint8_t> requested;
  std::vector<uint8_t> requestedHost;
  PinnedBuffer<uint32_t> entriesHost[2];
  Event entriesCopied[2];
  int entriesNext = 0;

  // Staging: pinned host buffers the bricks are packed into, device buffers they are copied to.
  PinnedBuffer<std::byte> pinned[2];
  DeviceBuffer<std::byte> staged[2];
  Event copyStart[2], copyDone[2], scatterDone[2];
  bool timingPending[2] = {false, false};
  int stagingNext = 0;

  Stream compute, uploads;
  TicketEvent passes[kTicketRing];
  TicketEvent uploadEvents[kTicketRing];
  uint64_t lastUpload = 0;

  // The frame.
  core::FrameParams frame;
  int tableSize = 0;
  DeviceBuffer<core::Vec4> table;
  DeviceBuffer<uint32_t> regionBegin;
  DeviceBuffer<core::RaySegment> segments;
  bool useWorklist = false;
  DeviceBuffer<core::RayState> states;
  DeviceBuffer<float4> image;
  DeviceBuffer<unsigned long long> counters;
  bool firstPass = true;
  BrickFrameTimes times;

  void collectPassTiming(TicketEvent& e) {
    if (e.timed) return;
    VOLCAST_CUDA_CHECK(cudaEventSynchronize(e.stop.get()));
    float ms = 0;
    VOLCAST_CUDA_CHECK(cudaEventElapsedTime(&ms, e.start.get(), e.stop.get()));
    times.kernelMs += ms;
    e.timed = true;
  }

  void collectCopyTiming(int r) {
    if (!timingPending[r]) return;
    VOLCAST_CUDA_CHECK(cudaEventSynchronize(scatterDone[r].get()));
    float copy = 0, scatter = 0;
    VOLCAST_CUDA_CHECK(cudaEventElapsedTime(&copy, copyStart[r].get(), copyDone[r].get()));
    VOLCAST_CUDA_CHECK(cudaEventElapsedTime(&scatter, copyDone[r].get(), scatterDone[r].get()));
    times.copyMs += copy;
    times.scatterMs += scatter;
    timingPending[r] = false;
  }

  TicketEvent* passEvent(uint64_t ticket) {
    TicketEvent& e = passes[ticket % kTicketRing];
    return e.ticket == ticket ? &e : nullptr;
  }
  TicketEvent* uploadEvent(uint64_t ticket) {
    TicketEvent& e = uploadEvents[ticket % kTicketRing];
    return e.ticket == ticket ? &e : nullptr;
  }

  void packBatch(const uint32_t* pairs, std::size_t count, std::byte* dst) {
    const std::byte* volume = static_cast<const std::byte*>(spec.voxels);
    const std::size_t vs = voxelBytes(spec.type);
    const int threads = std::max(1, std::min<int>(spec.packThreads, int(count)));
    auto work = [&](int t) {
      for (std::size_t i = std::size_t(t); i < count; i += std::size_t(threads))
        core::packBrick(volume, vs, spec.layout, pairs[2 * i], dst + i * slotBytes);
    };
    if (threads == 1) {
      work(0);
      return;
    }
    std::vector<std::thread> pool;
    pool.reserve(std::size_t(threads));
    for (int t = 0; t < threads; ++t)
      pool.emplace_back(work, t);
    for (std::thread& th : pool)
      th.join();
  }
};

BrickRenderer::BrickRenderer(int device) : impl_(nullptr) {
  DeviceInfo info = openDevice(device, "bricked CUDA renderer");
  impl_ = std::make_unique<Impl>();
  impl_->info = std::move(info);
  impl_->counters.resize(2);
}

BrickRenderer::~BrickRenderer() {
  if (impl_) {
    (void)cudaStreamSynchronize(impl_->uploads.get());
    (void)cudaStreamSynchronize(impl_->compute.get());
  }
}

const DeviceInfo& BrickRenderer::device() const noexcept {
  return impl_->info;
}
bool BrickRenderer::hasPool() const noexcept {
  return impl_->ready;
}
uint32_t BrickRenderer::slots() const noexcept {
  return impl_->ready ? impl_->spec.slots : 0;
}
core::Int3 BrickRenderer::slotGrid() const noexcept {
  return impl_->grid;
}

void BrickRenderer::setPool(const BrickPoolSpec& spec) {
  Impl& m = *impl_;
  const core::BrickLayout& l = spec.layout;
  if (!spec.voxels || !spec.constants) {
    throw Error(ErrorKind::Runtime, spec.what + ": bricked pool: no voxels or constants");
  }
  if (spec.slots < 1 || spec.slots > core::kMaxBrickSlots) {
    throw Error(ErrorKind::Runtime, spec.what + ": bricked pool: slots: expected 1.." +
                                        std::to_string(core::kMaxBrickSlots) + ", found " +
                                        std::to_string(spec.slots));
  }
  // Drop the old pool first (a replacement of the same size must fit), after pending work.
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.uploads.get()));
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.compute.get()));
  m.ready = false;
  m.atlasSurface.reset();
  m.atlasTexture.reset();
  m.atlas.reset();
  m.linearPool = DeviceBuffer<std::byte>();
  for (int r = 0; r < 2; ++r)
    m.timingPending[r] = false;

  BrickPoolSpec s = spec;
  if (s.packThreads <= 0) s.packThreads = int(std::max(1u, std::thread::hardware_concurrency()));
  const std::size_t slotBytes = brickSlotBytes(l, s.type);
  if (s.stagingBytes < slotBytes) s.stagingBytes = slotBytes;
  const int stored = l.stored();
  core::Int3 grid{1, 1, int(s.slots)};
  if (s.sampler == SamplerPath::Texture) {
    grid = atlasGrid(s.slots, stored, m.info.maxTexture3D);
    const uint64_t fit = uint64_t(grid.x) * uint64_t(grid.y) * uint64_t(grid.z);
    s.slots = uint32_t(std::min<uint64_t>(fit, s.slots));
  }
  const uint64_t bytes = brickPoolDeviceBytes(l, s.type, s.slots, s.stagingBytes);
  uint64_t freeBytes = 0, totalBytes = 0;
  deviceMemory(&freeBytes, &totalBytes);
  requireDeviceMemory(bytes, freeBytes, totalBytes,
                      s.what + " (brick pool of " + std::to_string(s.slots) + " bricks of " +
                          std::to_string(stored) + "^3 " + toString(s.type) + ", " +
                          formatMiB(bytes) + " with tables and staging)",
                      m.info.name);

  if (s.sampler == SamplerPath::Texture) {
    const cudaChannelFormatDesc ch = voxelChannel(s.type);
    const cudaExtent extent =
        make_cudaExtent(size_t(grid.x) * stored, size_t(grid.y) * stored, size_t(grid.z) * stored);
    cudaArray_t a = nullptr;
    VOLCAST_CUDA_CHECK(cudaMalloc3DArray(&a, &ch, extent, cudaArraySurfaceLoadStore));
    m.atlas = CudaArray::adopt(a);
    m.atlasTexture = makeVoxelTexture(a, s.type);
    m.atlasSurface.create(a);
  } else {
    m.linearPool.resize(size_t(s.slots) * slotBytes);
  }
  const uint32_t bricks = l.brickCount();
  m.entries.resize(bricks);
  m.requested.resize(bricks);
  m.requestedHost.assign(bricks, 0);
  m.constantsHost.assign(spec.constants, spec.constants + bricks);
  m.constants.upload(m.constantsHost.data(), bricks, m.compute.get());
  for (int r = 0; r < 2; ++r) {
    m.entriesHost[r].resize(bricks);
    m.pinned[r].resize(s.stagingBytes + 16 + (s.stagingBytes / slotBytes + 1) * 4);
    m.staged[r].resize(m.pinned[r].size());
  }
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.compute.get()));
  s.constants = m.constantsHost.data();
  m.spec = s;
  m.grid = grid;
  m.slotBytes = slotBytes;
  m.ready = true;
}

void BrickRenderer::beginFrame(const core::FrameParams& f, const core::Vec4* table, int tableSize,
                               const WorklistInput* wl) {
  Impl& m = *impl_;
  if (!m.ready) throw Error(ErrorKind::Usage, "bricked CUDA renderer: no pool was set");
  if (f.dims.x != m.spec.layout.dims.x || f.dims.y != m.spec.layout.dims.y ||
      f.dims.z != m.spec.layout.dims.z) {
    throw Error(ErrorKind::Runtime,
                "bricked CUDA renderer: the frame's volume dims differ from "
                "the pool's");
  }
  if (!table || tableSize < 2) {
    throw Error(ErrorKind::Runtime, "bricked CUDA renderer: the TF table needs 2 entries or more");
  }
  const core::TileGeometry& g = f.tiles;
  if (blockThreadsFor(g) > kMaxBlockThreads) {
    throw Error(ErrorKind::Usage, "bricked CUDA renderer: tile " + std::to_string(g.tileWidth) +
                                      "x" + std::to_string(g.tileHeight) + " needs more than " +
                                      std::to_string(kMaxBlockThreads) + " threads per block");
  }
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.compute.get()));
  m.frame = f;
  m.tableSize = tableSize;
  m.table.upload(table, size_t(tableSize), m.compute.get());
  m.useWorklist = wl != nullptr;
  if (wl) {
    if (wl->view.firstRegion != 0 ||
        wl->regionCount != size_t(g.tileCount()) * size_t(g.regionsPerTile())) {
      throw Error(ErrorKind::Runtime, "bricked CUDA renderer: the work lists must cover the frame");
    }
    m.regionBegin.upload(wl->view.regionBegin, wl->regionCount + 1, m.compute.get());
    m.segments.resize(std::max<size_t>(wl->segmentCount, 1));
    m.segments.upload(wl->view.segments, wl->segmentCount, m.compute.get());
  }
  const size_t pixels = size_t(g.imageWidth) * size_t(g.imageHeight);
  m.states.resize(pixels);
  m.image.resize(pixels);
  VOLCAST_CUDA_CHECK(
      cudaMemsetAsync(m.counters.get(), 0, 2 * sizeof(unsigned long long), m.compute.get()));
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.compute.get()));
  for (TicketEvent& e : m.passes)
    e.timed = true;
  m.firstPass = true;
  m.times = BrickFrameTimes{};
}

void BrickRenderer::upload(uint64_t ticket, const uint32_t* pairs, std::size_t count,
                           uint64_t afterPass) {
  Impl& m = *impl_;
  if (!m.ready) throw Error(ErrorKind::Usage, "bricked CUDA renderer: no pool was set");
  const auto t0 = HostClock::now();
  const core::BrickLayout& l = m.spec.layout;
  for (std::size_t i = 0; i < count; ++i) {
    if (pairs[2 * i] >= l.brickCount() || pairs[2 * i + 1] >= m.spec.slots) {
      throw Error(ErrorKind::Runtime, "bricked CUDA renderer: upload of brick " +
                                          std::to_string(pairs[2 * i]) + " into slot " +
                                          std::to_string(pairs[2 * i + 1]) + " is out of range");
    }
  }
  if (afterPass) {
    if (TicketEvent* e = m.passEvent(afterPass)) {
      VOLCAST_CUDA_CHECK(cudaStreamWaitEvent(m.uploads.get(), e->stop.get(), 0));
    }
  }
  const std::size_t perBatch = std::max<std::size_t>(1, m.spec.stagingBytes / m.slotBytes);
  const int stored = l.stored();
  const uint32_t voxels = l.storedVoxels();
  std::vector<uint32_t> slotList;
  for (std::size_t i0 = 0; i0 < count; i0 += perBatch) {
    const std::size_t n = std::min(perBatch, count - i0);
    const int r = m.stagingNext;
    m.stagingNext ^= 1;
    // The previous copy out of this pinned buffer must be done before it is refilled.
    VOLCAST_CUDA_CHECK(cudaEventSynchronize(m.copyDone[r].get()));
    m.collectCopyTiming(r);
    const auto tp = HostClock::now();
    std::byte* host = m.pinned[r].get();
    m.packBatch(pairs + 2 * i0, n, host);
    const std::size_t dataBytes = n * m.slotBytes;
    const std::size_t slotOffset = (dataBytes + 15) & ~std::size_t(15);
    uint32_t* slotsOut = reinterpret_cast<uint32_t*>(host + slotOffset);
    for (std::size_t i = 0; i < n; ++i)
      slotsOut[i] = pairs[2 * (i0 + i) + 1];
    m.times.packMs += msSince(tp);
    const std::size_t bytes = slotOffset + n * 4;
    cudaStream_t st = m.uploads.get();
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.copyStart[r].get(), st));
    VOLCAST_CUDA_CHECK(cudaMemcpyAsync(m.staged[r].get(), host, bytes, cudaMemcpyHostToDevice, st));
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.copyDone[r].get(), st));
    const std::byte* dev = m.staged[r].get();
    const uint32_t* devSlots = reinterpret_cast<const uint32_t*>(dev + slotOffset);
    const dim3 blocks(std::max(1u, std::min(8u, (voxels + 255) / 256)), unsigned(n));
    if (m.spec.sampler == SamplerPath::Texture) {
      const cudaSurfaceObject_t surf = m.atlasSurface.get();
      switch (m.spec.type) {
        case VoxelKind::U8:
          scatterToAtlas<uint8_t><<<blocks, 256, 0, st>>>(
              reinterpret_cast<const uint8_t*>(dev), devSlots, stored, m.grid.x, m.grid.y, surf);
          break;
        case VoxelKind::U16:
          scatterToAtlas<uint16_t><<<blocks, 256, 0, st>>>(
              reinterpret_cast<const uint16_t*>(dev), devSlots, stored, m.grid.x, m.grid.y, surf);
          break;
        case VoxelKind::I16:
          scatterToAtlas<int16_t><<<blocks, 256, 0, st>>>(
              reinterpret_cast<const int16_t*>(dev), devSlots, stored, m.grid.x, m.grid.y, surf);
          break;
        case VoxelKind::F32:
          scatterToAtlas<float><<<blocks, 256, 0, st>>>(reinterpret_cast<const float*>(dev),
                                                        devSlots, stored, m.grid.x, m.grid.y, surf);
          break;
      }
      VOLCAST_CUDA_CHECK_LAUNCH("scatterToAtlas");
    } else {
      switch (m.spec.type) {
        case VoxelKind::U8:
          scatterToLinear<uint8_t>
              <<<blocks, 256, 0, st>>>(reinterpret_cast<const uint8_t*>(dev), devSlots, voxels,
                                       reinterpret_cast<uint8_t*>(m.linearPool.get()));
          break;
        case VoxelKind::U16:
          scatterToLinear<uint16_t>
              <<<blocks, 256, 0, st>>>(reinterpret_cast<const uint16_t*>(dev), devSlots, voxels,
                                       reinterpret_cast<uint16_t*>(m.linearPool.get()));
          break;
        case VoxelKind::I16:
          scatterToLinear<int16_t>
              <<<blocks, 256, 0, st>>>(reinterpret_cast<const int16_t*>(dev), devSlots, voxels,
                                       reinterpret_cast<int16_t*>(m.linearPool.get()));
          break;
        case VoxelKind::F32:
          scatterToLinear<float>
              <<<blocks, 256, 0, st>>>(reinterpret_cast<const float*>(dev), devSlots, voxels,
                                       reinterpret_cast<float*>(m.linearPool.get()));
          break;
      }
      VOLCAST_CUDA_CHECK_LAUNCH("scatterToLinear");
    }
    VOLCAST_CUDA_CHECK(cudaEventRecord(m.scatterDone[r].get(), st));
    m.timingPending[r] = true;
    m.times.uploadBytes += dataBytes;
    m.times.uploadBricks += n;
  }
  TicketEvent& e = m.uploadEvents[ticket % kTicketRing];
  e.ticket = ticket;
  VOLCAST_CUDA_CHECK(cudaEventRecord(e.stop.get(), m.uploads.get()));
  m.lastUpload = ticket;
  m.times.uploadCallMs += msSince(t0);
}

void BrickRenderer::launchPass(uint64_t ticket, const uint32_t* entries, std::size_t count) {
  Impl& m = *impl_;
  if (!m.ready) throw Error(ErrorKind::Usage, "bricked CUDA renderer: no pool was set");
  const core::BrickLayout& l = m.spec.layout;
  if (count != l.brickCount()) {
    throw Error(ErrorKind::Runtime, "bricked CUDA renderer: " + std::to_string(count) +
                                        " entries for " + std::to_string(l.brickCount()) +
                                        " bricks");
  }
  cudaStream_t cs = m.compute.get();
  const int j = m.entriesNext;
  m.entriesNext ^= 1;
  VOLCAST_CUDA_CHECK(cudaEventSynchronize(m.entriesCopied[j].get()));
  std::memcpy(m.entriesHost[j].get(), entries, count * sizeof(uint32_t));
  if (m.lastUpload) {
    if (TicketEvent* u = m.uploadEvent(m.lastUpload)) {
      VOLCAST_CUDA_CHECK(cudaStreamWaitEvent(cs, u->stop.get(), 0));
    }
  }
  VOLCAST_CUDA_CHECK(cudaMemcpyAsync(m.entries.get(), m.entriesHost[j].get(),
                                     count * sizeof(uint32_t), cudaMemcpyHostToDevice, cs));
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.entriesCopied[j].get(), cs));
  VOLCAST_CUDA_CHECK(cudaMemsetAsync(m.counters.get(), 0, sizeof(unsigned long long), cs));
  VOLCAST_CUDA_CHECK(cudaMemsetAsync(m.requested.get(), 0, count, cs));

  const core::FrameParams& f = m.frame;
  BrickPassArgs a;
  a.tileCount = f.tiles.tileCount();
  a.blockThreads = blockThreadsFor(f.tiles);
  a.useWorklist = m.useWorklist;
  a.worklist = DeviceWorklist{m.regionBegin.get(), m.segments.get(), 0, 0};
  a.states = m.states.get();
  a.out = m.image.get();
  a.requested = m.requested.get();
  a.counters = m.counters.get();
  a.firstPass = m.firstPass ? 1 : 0;
  a.stream = cs;
  TicketEvent& e = m.passes[ticket % kTicketRing];
  m.collectPassTiming(e);  // a pass kTicketRing tickets old: long finished
  e.ticket = ticket;
  e.timed = false;
  VOLCAST_CUDA_CHECK(cudaEventRecord(e.start.get(), cs));
  const GlobalTable global{m.table.get(), m.tableSize};
  if (m.spec.sampler == SamplerPath::Texture) {
    const bool shared = m.tableSize <= kMaxSharedTableEntries;
    a.sharedBytes = shared ? m.tableSize * 16 : 0;
    TextureBrickPool pool;
    pool.atlas = m.atlasTexture.get();
    pool.entries = m.entries.get();
    pool.constants = m.constants.get();
    pool.layout = l;
    pool.slotsX = m.grid.x;
    pool.slotsY = m.grid.y;
    launchBrickPassTexture(f, pool, SharedTable{m.table.get(), m.tableSize}, global, shared, a);
  } else {
    launchBrickPassStrict(f, m.spec.type, m.linearPool.get(), m.entries.get(), m.constants.get(), l,
                          m.spec.sampleScale, global, a);
  }
  VOLCAST_CUDA_CHECK(cudaEventRecord(e.stop.get(), cs));
  m.firstPass = false;
  ++m.times.passes;
}

uint64_t BrickRenderer::finishPass(uint64_t ticket, std::vector<uint32_t>* requested) {
  Impl& m = *impl_;
  TicketEvent* e = m.passEvent(ticket);
  if (!e) {
    throw Error(ErrorKind::Runtime,
                "bricked CUDA renderer: pass " + std::to_string(ticket) + " is not in flight");
  }
  VOLCAST_CUDA_CHECK(cudaEventSynchronize(e->stop.get()));
  unsigned long long unfinished = 0;
  VOLCAST_CUDA_CHECK(
      cudaMemcpy(&unfinished, m.counters.get(), sizeof unfinished, cudaMemcpyDeviceToHost));
  if (requested) {
    requested->clear();
    if (unfinished) {
      const std::size_t n = m.spec.layout.brickCount();
      VOLCAST_CUDA_CHECK(
          cudaMemcpy(m.requestedHost.data(), m.requested.get(), n, cudaMemcpyDeviceToHost));
      for (std::size_t b = 0; b < n; ++b) {
        if (m.requestedHost[b]) requested->push_back(uint32_t(b));
      }
    }
  }
  return unfinished;
}

BrickFrameTimes BrickRenderer::endFrame(float* rgba) {
  Impl& m = *impl_;
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.compute.get()));
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.uploads.get()));
  for (TicketEvent& e : m.passes)
    m.collectPassTiming(e);
  for (int r = 0; r < 2; ++r)
    m.collectCopyTiming(r);
  unsigned long long counts[2] = {0, 0};
  VOLCAST_CUDA_CHECK(cudaMemcpy(counts, m.counters.get(), sizeof counts, cudaMemcpyDeviceToHost));
  m.times.samples = counts[1];
  if (rgba) {
    const auto t0 = HostClock::now();
    const core::TileGeometry& g = m.frame.tiles;
    VOLCAST_CUDA_CHECK(cudaMemcpy(rgba, m.image.get(),
                                  size_t(g.imageWidth) * size_t(g.imageHeight) * sizeof(float4),
                                  cudaMemcpyDeviceToHost));
    m.times.downloadMs = msSince(t0);
  }
  return m.times;
}

double BrickRenderer::pinnedCopyGBps(std::size_t bytes, int repeats) {
  Impl& m = *impl_;
  PinnedBuffer<std::byte> host;
  host.resize(bytes);
  std::memset(host.get(), 1, bytes);
  DeviceBuffer<std::byte> dev(bytes);
  Event a, b;
  double best = 0;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    VOLCAST_CUDA_CHECK(cudaEventRecord(a.get(), m.uploads.get()));
    VOLCAST_CUDA_CHECK(
        cudaMemcpyAsync(dev.get(), host.get(), bytes, cudaMemcpyHostToDevice, m.uploads.get()));
    VOLCAST_CUDA_CHECK(cudaEventRecord(b.get(), m.uploads.get()));
    VOLCAST_CUDA_CHECK(cudaEventSynchronize(b.get()));
    float ms = 0;
    VOLCAST_CUDA_CHECK(cudaEventElapsedTime(&ms, a.get(), b.get()));
    if (ms > 0) best = std::max(best, double(bytes) / (double(ms) * 1e6));
  }
  return best;
}

}  // namespace volcast::cuda
