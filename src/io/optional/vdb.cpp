// OpenVDB .vdb through libopenvdb: a scalar grid (float, double or int32; the named one or the
// first), densified over its active voxels' bounding box straight into the volume (inactive
// voxels take the grid's background). Geometry from the grid's linear transform.
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <istream>
#include <mutex>
#include <span>
#include <sstream>
#include <streambuf>

#include "io/optional/vdb_layout.h"
#include "io/readers.h"
#include "io/volume_builder.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {

// The file's bytes as an istream for OpenVDB. Past the end it reads zeros (and says so after):
// OpenVDB does not look at a failed stream, so a read that failed would leave it counting with
// uninitialised values, and one that throws would leak the node being read (OpenVDB 10 inserts
// a child only once it is complete). Zeros end every count; the bytes it can allocate for stay
// bounded by what the file holds.
class BytesBuf : public std::streambuf {
 public:
  explicit BytesBuf(std::span<const std::byte> b)
      : begin_(const_cast<char*>(reinterpret_cast<const char*>(b.data()))),
        end_(begin_ + b.size()) {
    setg(begin_, begin_, end_);
  }
  bool overran() const noexcept { return overrun_ > 0; }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (overrun_ >= kMaxOverrun) return traits_type::eof();
    static char zeros[1 << 16];
    overrun_ += sizeof zeros;
    setg(zeros, zeros, zeros + sizeof zeros);
    return 0;
  }
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    const off_type size = end_ - begin_;
    const off_type here =
        overran() ? size + off_type(overrun_) - (egptr() - gptr()) : gptr() - begin_;
    const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? here : size;
    return seekpos(pos_type(base + off), std::ios_base::in);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode) override {
    if (pos < 0 || pos > end_ - begin_) return pos_type(off_type(-1));
    setg(begin_, begin_ + off_type(pos), end_);
    return pos;
  }

 private:
  static constexpr uint64_t kMaxOverrun = uint64_t(16) << 20;
  char *begin_, *end_;
  uint64_t overrun_ = 0;
};

// OpenVDB's warnings about a corrupt file go to std::cerr; while it reads they are kept out of
// the user's way (the error, if any, is ours).
class QuietCerr {
 public:
  QuietCerr() : old_(std::cerr.rdbuf(sink_.rdbuf())) {}
  ~QuietCerr() { std::cerr.rdbuf(old_); }
  QuietCerr(const QuietCerr&) = delete;
  QuietCerr& operator=(const QuietCerr&) = delete;

 private:
  std::ostringstream sink_;
  std::streambuf* old_;
};

openvdb::GridPtrVecPtr readGrids(std::span<const std::byte> bytes, const std::string& path) {
  const QuietCerr quiet;
  BytesBuf buf(bytes);
  std::istream in(&buf);
  openvdb::GridPtrVecPtr grids;
  try {
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    grids = stream.getGrids();
  } catch (const openvdb::Exception& e) {
    throwBadInput(path, "VDB data", "a readable OpenVDB file", e.what());
  } catch (const std::bad_alloc&) {
    throwBadInput(path, "VDB data", "sizes the file can hold",
                  "one too large to allocate (a corrupt size field)");
  }
  if (buf.overran() || !in) {
    throwBadInput(path, "VDB data", "complete grids", "the file ending early (truncated)");
  }
  return grids;
}

// The grid to read: the one named by --grid, else the first scalar float, double or int32 grid.
const VdbGridEntry& chooseGrid(const VdbLayout& layout, const LoadContext& ctx) {
  const std::string& want = ctx.options.gridName;
  std::string names;
  for (const VdbGridEntry& g : layout.grids) {
    if (want.empty() ? isScalarVdbGrid(g) : g.name == want) return g;
    names += (names.empty() ? "" : ", ") + g.name;
  }
  throwBadInput(
      ctx.path, "grid",
      want.empty() ? "a scalar float, double or int32 grid" : "a grid named '" + want + "'",
      names.empty() ? "no grids" : "grids " + names);
}

// Densifies grid over bbox into an x-fastest float buffer (OpenVDB's LayoutXYZ).
template <class GridT>
void densify(const GridT& grid, const openvdb::CoordBBox& bbox, float* out) {
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(bbox, out);
  openvdb::tools::copyToDense(grid, dense);
}

}  // namespace

Volume readVdb(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx) {
  const std::string& path = ctx.path;
  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });
  // The file's bytes (read, not mapped), their layout checked (the chosen grid through to its
  // last leaf), then that grid alone parsed by io::Stream over them (io::File would map the file
  // and return grids with missing voxel buffers for a truncated one).
  const VdbLayout layout = readVdbLayout(file->bytes(), path);
  const VdbGridEntry& entry = chooseGrid(layout, ctx);
  checkVdbGrid(file->bytes(), entry, path);
  const std::string one = vdbWithOneGrid(file->bytes(), layout, entry);
  const openvdb::GridPtrVecPtr grids =
      readGrids(std::as_bytes(std::span(one.data(), one.size())), path);
  if (grids->size() != 1) {
    throwBadInput(path, "grid " + entry.name, "one grid read", std::to_string(grids->size()));
  }
  const openvdb::GridBase::Ptr base = grids->front();
  if (!base->isType<openvdb::FloatGrid>() && !base->isType<openvdb::DoubleGrid>() &&
      !base->isType<openvdb::Int32Grid>()) {
    throwBadInput(path, "grid " + base->getName(), "a scalar float, double or int32 grid",
                  "type " + base->valueType());
  }
  const openvdb::CoordBBox bbox = base->evalActiveVoxelBoundingBox();
  if (bbox.empty()) throwBadInput(path, "grid " + base->getName(), "active voxels", "none");
  // OpenVDB's own box arithmetic (dim(), and the midpoint of CoordBBox's TBB split when it
  // densifies) overflows int for coordinates near 2^31: found by fuzz_vdb (2026-12-17).
  constexpr int kCoordLimit = 1 << 30;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(int64_t(bbox.min()[a])) >= kCoordLimit ||
        std::abs(int64_t(bbox.max()[a])) >= kCoordLimit) {
      auto text = [](const openvdb::Coord& c) {
        return std::to_string(c.x()) + "," + std::to_string(c.y()) + "," + std::to_string(c.z());
      };
      throwBadInput(path, "active bounding box", "coordinates within +-2^30",
                    text(bbox.min()) + " .. " + text(bbox.max()));
    }
  }
  const openvdb::Coord dim = bbox.dim();
  const long double dense = (long double)dim.x() * dim.y() * dim.z();
  const long double active = (long double)base->activeVoxelCount();
  if (dense > active * 4096 + 1e6) {  // two far-apart voxels would densify to a huge box
    throwBadInput(
        path, "active bounding box",
        "at most 4096x the active voxels (" + std::to_string((long long)active) + ")",
        std::to_string(dim.x()) + "x" + std::to_string(dim.y()) + "x" + std::to_string(dim.z()));
  }
  const openvdb::math::Transform& xf = base->transform();
  if (!xf.isLinear()) {
    throwBadInput(path, "transform", "a linear (affine) transform", xf.mapType());
  }
  VolumeSpec spec;
  spec.stored = StoredType::F32;
  spec.dimsField = "active bounding box";
  FileGeometry& g = spec.geometry;
  g.dims = {dim.x(), dim.y(), dim.z()};
  const openvdb::Vec3d o = xf.indexToWorld(bbox.min());
  g.origin = {o.x(), o.y(), o.z()};
  for (int a = 0; a < 3; ++a) {
    openvdb::Coord step = bbox.min();
    step[a] += 1;
    const openvdb::Vec3d v = xf.indexToWorld(step) - o;
    g.spacing[a] = v.length();
    for (int r = 0; r < 3; ++r)
      g.direction[r * 3 + a] = g.spacing[a] > 0 ? v[r] / g.spacing[a] : (r == a ? 1 : 0);
  }
  g.spacingField = "transform (voxel size)";
  spec.maxDecodedBytes = dense * 4;  // bounded above by the active-voxel check
  if (!base->isType<openvdb::FloatGrid>()) {
    ctx.note("grid " + base->getName() + " (" + base->valueType() + ") converted to f32");
  }
  const Placement p = placeAxisAligned(g, path);
  VolumeBuilder b(spec, ctx);
  auto run = [&](float* out) {
    if (auto fg = openvdb::gridPtrCast<openvdb::FloatGrid>(base)) {
      densify(*fg, bbox, out);
    } else if (auto dg = openvdb::gridPtrCast<openvdb::DoubleGrid>(base)) {
      densify(*dg, bbox, out);
    } else if (auto ig = openvdb::gridPtrCast<openvdb::Int32Grid>(base)) {
      densify(*ig, bbox, out);
    }
  };
  if (p.map.identity()) {
    // Straight into the volume's voxels: the writer only has to count them.
    float* out = reinterpret_cast<float*>(b.writer().directTarget());
    if (!out) throw Error(ErrorKind::Runtime, path + ": VDB densify: no direct target");
    run(out);
    b.writer().markAllWritten();
  } else {
    std::vector<float> tmp(static_cast<std::size_t>(dense));
    run(tmp.data());
    b.writer().push(std::as_bytes(std::span<const float>(tmp)));
  }
  return b.finish();
}

}  // namespace volcast::io
