// The CUDA renderer: device data (volume texture, TF table, work lists, image) and the frame
// launch. Every CUDA call is checked; every allocation is preceded by a check of free memory.
#include "cuda/cuda_renderer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/voxel_format.h"
#include "cuda/device_buffer.h"
#include "cuda/device_texture.h"
#include "cuda/host_clock.h"
#include "cuda/render_launch.h"
#include "volcast/error.h"

namespace volcast::cuda {

namespace {

// Largest number of segments any tile of the frame has.
uint32_t maxSegmentsPerTile(const WorklistInput& w, int tiles, int regionsPerTile) {
  uint32_t m = 0;
  for (int t = 0; t < tiles; ++t) {
    const uint32_t* b = w.view.regionBegin + size_t(t) * regionsPerTile;
    m = std::max(m, b[regionsPerTile] - b[0]);
  }
  return m;
}

void validateWorklist(const WorklistInput& w, const core::TileGeometry& g) {
  const size_t regions = size_t(g.tileCount()) * size_t(g.regionsPerTile());
  auto bad = [](const std::string& what) {
    throw Error(ErrorKind::Runtime, "CUDA renderer: work list: " + what);
  };
  if (!w.view.regionBegin || (w.segmentCount && !w.view.segments)) bad("null arrays");
  if (w.view.firstRegion != 0) bad("a whole frame's lists must start at region 0");
  if (w.regionCount != regions) {
    bad("expected " + std::to_string(regions) + " regions for the frame's tiles, found " +
        std::to_string(w.regionCount));
  }
  for (size_t r = 0; r < regions; ++r) {
    if (w.view.regionBegin[r + 1] < w.view.regionBegin[r]) {
      bad("regionBegin decreases at region " + std::to_string(r));
    }
  }
  if (w.view.regionBegin[regions] > w.segmentCount) {
    bad("regionBegin ends at " + std::to_string(w.view.regionBegin[regions]) + " but only " +
        std::to_string(w.segmentCount) + " segments were given");
  }
}

}  // namespace

std::size_t voxelBytes(VoxelKind kind) noexcept {
  return core::voxelFormat(kind).bytes;
}

const char* toString(VoxelKind kind) noexcept {
  return core::voxelFormat(kind).name;
}

int deviceCount() noexcept {
  int n = 0;
  const cudaError_t e = cudaGetDeviceCount(&n);
  if (e != cudaSuccess) {
    (void)cudaGetLastError();
    return 0;
  }
  return n;
}

DeviceInfo openDevice(int device, const char* what) {
  const int n = deviceCount();
  if (device < 0 || device >= n) {
    throw Error(ErrorKind::Runtime, std::string(what) + ": device " + std::to_string(device) +
                                        " requested, but " + std::to_string(n) +
                                        " CUDA device(s) are present");
  }
  VOLCAST_CUDA_CHECK(cudaSetDevice(device));
  cudaDeviceProp p{};
  VOLCAST_CUDA_CHECK(cudaGetDeviceProperties(&p, device));
  DeviceInfo d;
  d.ordinal = device;
  d.name = p.name;
  d.computeMajor = p.major;
  d.computeMinor = p.minor;
  d.smCount = p.multiProcessorCount;
  VOLCAST_CUDA_CHECK(cudaDeviceGetAttribute(&d.clockKHz, cudaDevAttrClockRate, device));
  d.totalBytes = p.totalGlobalMem;
  d.sharedPerBlock = p.sharedMemPerBlock;
  d.sharedPerBlockOptin = p.sharedMemPerBlockOptin;
  d.l2Bytes = size_t(p.l2CacheSize);
  for (int i = 0; i < 3; ++i)
    d.maxTexture3D[i] = p.maxTexture3D[i];
  return d;
}

int checkedBlockThreads(const core::TileGeometry& g) {
  const int threads = blockThreadsFor(g);
  if (threads > kMaxBlockThreads) {
    throw Error(ErrorKind::Usage, "CUDA renderer: tile " + std::to_string(g.tileWidth) + "x" +
                                      std::to_string(g.tileHeight) + " with regions of k=" +
                                      std::to_string(g.regionSize) + " needs " +
                                      std::to_string(threads) + " threads per block; at most " +
                                      std::to_string(kMaxBlockThreads) + " are supported");
  }
  return threads;
}

std::string DeviceInfo::describe() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s (sm_%d%d, %d SMs, %.1f GiB)", name.c_str(), computeMajor,
                computeMinor, smCount, double(totalBytes) / double(1ull << 30));
  return buf;
}

struct FrameRenderer::Impl {
  DeviceInfo info;

  // The volume: a 3D texture, and for the strict path a linear copy made on first use.
  CudaArray volumeArray;
  TextureObject volumeTexture;
  core::Int3 dims;
  VoxelKind kind = VoxelKind::U8;
  float scale = 1.0f;
  std::string what;
  DeviceBuffer<std::byte> volumeLinear;

  // The baked TF table: memory (shared-memory and strict paths) and a 1D texture.
  std::vector<core::Vec4> tableHost;
  DeviceBuffer<core::Vec4> tableBuffer;
  CudaArray tableArray;
  TextureObject tableTexture;

  DeviceBuffer<uint32_t> regionBegin;
  DeviceBuffer<core::RaySegment> segments;
  DeviceBuffer<float4> image;
  DeviceBuffer<unsigned long long> counters;
  Stream stream;
  Event start, stop;

  void uploadTable(const core::Vec4* table, int n) {
    if (int(tableHost.size()) == n &&
        std::memcmp(tableHost.data(), table, sizeof(core::Vec4) * size_t(n)) == 0) {
      return;
    }
    const bool resized = tableHost.size() != size_t(n) || !tableArray.get();
    tableHost.assign(table, table + n);
    tableBuffer.upload(table, size_t(n), stream.get());
    if (resized) {
      tableTexture.reset();
      tableArray.reset();
      const cudaChannelFormatDesc d = cudaCreateChannelDesc<float4>();
      cudaArray_t a = nullptr;
      VOLCAST_CUDA_CHECK(cudaMallocArray(&a, &d, size_t(n), 0));
      tableArray = CudaArray::adopt(a);
      cudaTextureDesc tex{};
      tex.addressMode[0] = cudaAddressModeClamp;
      tex.filterMode = cudaFilterModeLinear;
      tex.readMode = cudaReadModeElementType;
      tex.normalizedCoords = 0;
      tableTexture = TextureObject::create(arrayResource(a), tex);
    }
    VOLCAST_CUDA_CHECK(cudaMemcpy2DToArrayAsync(
        tableArray.get(), 0, 0, table, sizeof(core::Vec4) * size_t(n),
        sizeof(core::Vec4) * size_t(n), 1, cudaMemcpyHostToDevice, stream.get()));
  }

  void ensureLinearVolume() {
    if (volumeLinear.get()) return;
    const uint64_t bytes = uint64_t(dims.x) * dims.y * dims.z * voxelBytes(kind);
    uint64_t freeBytes = 0, total = 0;
    deviceMemory(&freeBytes, &total);
    requireDeviceMemory(bytes, freeBytes, total, what + " (linear copy for the strict path)",
                        info.name);
    volumeLinear.resize(bytes);
    cudaMemcpy3DParms p{};
    p.srcArray = volumeArray.get();
    p.dstPtr = make_cudaPitchedPtr(volumeLinear.get(), size_t(dims.x) * voxelBytes(kind),
                                   size_t(dims.x), size_t(dims.y));
    p.extent = make_cudaExtent(size_t(dims.x), size_t(dims.y), size_t(dims.z));
    p.kind = cudaMemcpyDeviceToDevice;
    VOLCAST_CUDA_CHECK(cudaMemcpy3DAsync(&p, stream.get()));
  }
};

FrameRenderer::FrameRenderer(int device) : impl_(nullptr) {
  DeviceInfo info = openDevice(device, "CUDA renderer");
  impl_ = std::make_unique<Impl>();
  impl_->info = std::move(info);
  impl_->counters.resize(2);
}

FrameRenderer::~FrameRenderer() = default;

const DeviceInfo& FrameRenderer::device() const noexcept {
  return impl_->info;
}

bool FrameRenderer::hasVolume() const noexcept {
  return impl_->volumeTexture.get() != 0;
}

void FrameRenderer::setVolume(const VolumeUpload& v) {
  Impl& m = *impl_;
  const DeviceInfo& d = m.info;
  if (!v.data || v.dims.x < 1 || v.dims.y < 1 || v.dims.z < 1) {
    throw Error(ErrorKind::Runtime, v.what + ": no voxels to upload");
  }
  if (v.dims.x > d.maxTexture3D[0] || v.dims.y > d.maxTexture3D[1] ||
      v.dims.z > d.maxTexture3D[2]) {
    throw Error(ErrorKind::Runtime,
                v.what + ": dims " + std::to_string(v.dims.x) + "x" + std::to_string(v.dims.y) +
                    "x" + std::to_string(v.dims.z) + " exceed the 3D texture limit " +
                    std::to_string(d.maxTexture3D[0]) + "x" + std::to_string(d.maxTexture3D[1]) +
                    "x" + std::to_string(d.maxTexture3D[2]) + " of " + d.name);
  }
  // Free the old volume first, so a replacement of the same size fits.
  m.volumeTexture.reset();
  m.volumeArray.reset();
  m.volumeLinear = DeviceBuffer<std::byte>();
  const uint64_t bytes =
      uint64_t(v.dims.x) * uint64_t(v.dims.y) * uint64_t(v.dims.z) * voxelBytes(v.type);
  uint64_t freeBytes = 0, total = 0;
  deviceMemory(&freeBytes, &total);
  requireDeviceMemory(bytes, freeBytes, total,
                      v.what + " (" + std::to_string(v.dims.x) + "x" + std::to_string(v.dims.y) +
                          "x" + std::to_string(v.dims.z) + " " + toString(v.type) + ")",
                      d.name);

  const cudaChannelFormatDesc ch = voxelChannel(v.type);
  const cudaExtent extent = make_cudaExtent(size_t(v.dims.x), size_t(v.dims.y), size_t(v.dims.z));
  cudaArray_t a = nullptr;
  VOLCAST_CUDA_CHECK(cudaMalloc3DArray(&a, &ch, extent));
  m.volumeArray = CudaArray::adopt(a);
  cudaMemcpy3DParms p{};
  p.srcPtr = make_cudaPitchedPtr(const_cast<void*>(v.data), size_t(v.dims.x) * voxelBytes(v.type),
                                 size_t(v.dims.x), size_t(v.dims.y));
  p.dstArray = a;
  p.extent = extent;
  p.kind = cudaMemcpyDefault;  // host voxels, or a device array's (copied device to device)
  VOLCAST_CUDA_CHECK(cudaMemcpy3D(&p));

  m.volumeTexture = makeVoxelTexture(a, v.type);
  m.dims = v.dims;
  m.kind = v.type;
  m.scale = v.sampleScale;
  m.what = v.what;
}

FrameResult FrameRenderer::render(const core::FrameParams& f, const core::Vec4* table,
                                  int tableSize, const WorklistInput* wl,
                                  const KernelOptions& options, float* rgba) {
  Impl& m = *impl_;
  if (!hasVolume()) throw Error(ErrorKind::Usage, "CUDA renderer: no volume was set");
  if (f.dims.x != m.dims.x || f.dims.y != m.dims.y || f.dims.z != m.dims.z) {
    throw Error(ErrorKind::Runtime,
                "CUDA renderer: the frame's volume dims differ from the "
                "uploaded volume's");
  }
  if (!table || tableSize < 2) {
    throw Error(ErrorKind::Runtime, "CUDA renderer: the TF table needs at least 2 entries");
  }
  const core::TileGeometry& g = f.tiles;
  const int threads = checkedBlockThreads(g);
  FrameResult result;
  const auto t0 = HostClock::now();
  m.uploadTable(table, tableSize);
  if (options.sampler == SamplerPath::Strict) m.ensureLinearVolume();

  const size_t pixels = size_t(g.imageWidth) * size_t(g.imageHeight);
  m.image.resize(pixels);

  RenderLaunch l;
  l.firstTile = 0;
  l.tileCount = g.tileCount();
  l.blockThreads = threads;
  l.out = m.image.get();
  l.counters = m.counters.get();
  l.stream = m.stream.get();

  // Shared memory: the table (when read from memory) and the tile's lists, within the default
  // 48 KiB per block so that several blocks share an SM.
  const int sharedLimit = int(std::min<size_t>(m.info.sharedPerBlock, 48 * 1024));
  const bool strict = options.sampler == SamplerPath::Strict;
  TablePath tablePath = options.table;
  if (tablePath == TablePath::Shared && tableSize > kMaxSharedTableEntries) {
    tablePath = TablePath::Texture;  // a very large table: the 1D texture instead
  }
  const int beginEntries = wl ? paddedBeginEntries(g) : 0;
  const int tableEntries = !strict && tablePath == TablePath::Shared ? tableSize : 0;
  result.tablePath = strict ? TablePath::Shared : tablePath;

  if (wl) {
    validateWorklist(*wl, g);
    const size_t regions = wl->regionCount;
    m.regionBegin.upload(wl->view.regionBegin, regions + 1, l.stream);
    m.segments.resize(std::max<size_t>(wl->segmentCount, 1));  // never null, even when empty
    m.segments.upload(wl->view.segments, wl->segmentCount, l.stream);
    const uint32_t maxTile = maxSegmentsPerTile(*wl, g.tileCount(), g.regionsPerTile());
    const int room = (sharedLimit - tableEntries * 16 - beginEntries * 4) / 8;
    int capacity = std::min<int>(int(std::min<uint32_t>(maxTile, 1u << 20)), std::min(room, 1536));
    if (options.sharedSegmentCapacity >= 0) {
      capacity = std::min(capacity, options.sharedSegmentCapacity);
    }
    capacity = std::max(capacity, 0);
    for (int t = 0; t < g.tileCount(); ++t) {
      const uint32_t* b = wl->view.regionBegin + size_t(t) * g.regionsPerTile();
      if (b[g.regionsPerTile()] - b[0] > uint32_t(capacity)) ++result.tilesFromGlobal;
    }
    l.useWorklist = true;
    l.worklist = DeviceWorklist{m.regionBegin.get(), m.segments.get(), 0, capacity};
    l.layout = SharedLayout{tableEntries, beginEntries, capacity};
  } else {
    l.layout = SharedLayout{tableEntries, 0, 0};
  }
  result.uploadMs = msSince(t0);
  result.blockThreads = threads;
  result.sharedBytes = l.layout.bytes();

  VOLCAST_CUDA_CHECK(
      cudaMemsetAsync(m.counters.get(), 0, 2 * sizeof(unsigned long long), l.stream));
  if (options.poisonImage) {
    VOLCAST_CUDA_CHECK(cudaMemsetAsync(m.image.get(), 0xff, pixels * sizeof(float4), l.stream));
  }
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.start.get(), l.stream));
  if (l.tileCount > 0) {
    if (options.sampler == SamplerPath::Strict) {
      const GlobalTable table{m.tableBuffer.get(), tableSize};
      launchStrictKernel(f, m.kind, m.volumeLinear.get(), m.scale, table, l);
    } else {
      const TextureSampler s{m.volumeTexture.get()};
      const TextureClassifier tc{m.tableTexture.get(), float(tableSize - 1)};
      const SharedTable table{m.tableBuffer.get(), tableSize};
      launchTextureKernel(f, s, tablePath, table, tc, options.countFetches, l);
    }
  }
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.stop.get(), l.stream));
  unsigned long long counts[2] = {0, 0};
  VOLCAST_CUDA_CHECK(
      cudaMemcpyAsync(counts, m.counters.get(), sizeof counts, cudaMemcpyDeviceToHost, l.stream));
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(l.stream));
  float ms = 0;
  VOLCAST_CUDA_CHECK(cudaEventElapsedTime(&ms, m.start.get(), m.stop.get()));
  result.kernelMs = ms;
  result.samples = counts[0];
  result.fetches = counts[1];
  if (rgba) {
    const auto t1 = HostClock::now();
    VOLCAST_CUDA_CHECK(cudaMemcpyAsync(rgba, m.image.get(), pixels * sizeof(float4),
                                       cudaMemcpyDeviceToHost, l.stream));
    VOLCAST_CUDA_CHECK(cudaStreamSynchronize(l.stream));
    result.downloadMs = msSince(t1);
  }
  return result;
}

DeviceResources FrameRenderer::prepareResources(const core::Vec4* table, int tableSize,
                                                const KernelOptions& options) {
  Impl& m = *impl_;
  if (!hasVolume()) throw Error(ErrorKind::Usage, "CUDA renderer: no volume was set");
  if (!table || tableSize < 2) {
    throw Error(ErrorKind::Runtime, "CUDA renderer: the TF table needs at least 2 entries");
  }
  m.uploadTable(table, tableSize);
  const bool strict = options.sampler == SamplerPath::Strict;
  if (strict) m.ensureLinearVolume();
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.stream.get()));
  DeviceResources r;
  r.volumeTexture = m.volumeTexture.get();
  r.tableTexture = m.tableTexture.get();
  r.table = m.tableBuffer.get();
  r.tableSize = tableSize;
  r.volumeLinear = strict ? m.volumeLinear.get() : nullptr;
  r.kind = m.kind;
  r.scale = m.scale;
  r.tablePath = options.table;
  if (!strict && r.tablePath == TablePath::Shared && tableSize > kMaxSharedTableEntries) {
    r.tablePath = TablePath::Texture;
  }
  if (strict) r.tablePath = TablePath::Shared;
  r.sharedLimitBytes = int(std::min<size_t>(m.info.sharedPerBlock, 48 * 1024));
  return r;
}

}  // namespace volcast::cuda
