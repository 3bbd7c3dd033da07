// Each rank's part of a volume: copied out of a memory-mapped file by every rank (ranged
// reads), or loaded by rank 0 and sent (distributed.h).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dist/collective.h"
#include "dist/part_box.h"
#include "volcast/error.h"

namespace volcast {

namespace {

using dist::collectively;

// Test hook: the rank named here fails to read its part, as a rank with a bad disk would.
constexpr const char* kFailPartReadEnv = "VOLCAST_TEST_FAIL_PART_READ";

void injectedFailure(int rank, const std::string& source) {
  const char* v = std::getenv(kFailPartReadEnv);
  if (v && std::atoi(v) == rank) {
    throwBadInput(source, "part of rank " + std::to_string(rank), "its voxels",
                  std::string("a read failure (injected by ") + kFailPartReadEnv + ")");
  }
}

void takeGeometry(DistributedVolume& dv, const Volume& whole) {
  dv.whole = whole.dims();
  dv.type = whole.type();
  dv.spacing = whole.spacing;
  dv.origin = whole.origin;
  dv.direction = whole.direction;
  dv.source = whole.source;
}

// This rank's brick and box; every rank's cells for reports.
dist::PartBox planPart(DistributedVolume& dv, const MpiSession& s, int ghost) {
  const dist::Decomposition d =
      collectively(dist::commOf(s), [&] { return dist::splitKd(dv.whole, s.size()); });
  const dist::Brick& b = d.bricks[size_t(s.rank())];
  const dist::PartBox box = dist::partBoxOf(b, dv.whole, ghost);
  dv.lattice = dist::volumePartOf(b, box, dv.whole, dv.origin);
  dv.ghost = ghost;
  for (const dist::Brick& k : d.bricks)
    dv.bricks.push_back({k.lo[0], k.lo[1], k.lo[2], k.hi[0], k.hi[1], k.hi[2]});
  return box;
}

// Non-finite voxels of a float part's own cells (each voxel of the whole counted once).
uint64_t countOwnNonFinite(const Volume& part, const VolumePart& p) {
  if (part.type() != VoxelType::F32) return 0;
  const Dims d = part.dims();
  const int64_t whole[3] = {p.whole.x, p.whole.y, p.whole.z};
  int64_t from[3], to[3];  // own voxels, part index
  for (size_t a = 0; a < 3; ++a) {
    from[a] = p.lo[a] - p.offset[a];
    to[a] = (p.hi[a] == whole[a] - 1 ? p.hi[a] + 1 : p.hi[a]) - p.offset[a];
  }
  const float* v = part.as<float>();
  uint64_t n = 0;
  for (int64_t z = from[2]; z < to[2]; ++z)
    for (int64_t y = from[1]; y < to[1]; ++y)
      for (int64_t x = from[0]; x < to[0]; ++x)
        n += std::isfinite(v[(z * d.y + y) * d.x + x]) ? 0 : 1;
  return n;
}

// The whole volume's value range and non-finite count from the parts; NaN/Inf replaced by the
// whole volume's minimum, as the single-process loader does.
void reduceValues(DistributedVolume& dv, Volume& part, MPI_Comm comm) {
  const ValueRange r = part.valueRange();
  double lo = r.min, hi = -r.max;
  uint64_t bad = countOwnNonFinite(part, dv.lattice);
  double mins[2] = {lo, hi}, reduced[2];
  dist::checkMpi(MPI_Allreduce(mins, reduced, 2, MPI_DOUBLE, MPI_MIN, comm), "MPI_Allreduce");
  dist::checkMpi(MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_UINT64_T, MPI_SUM, comm),
                 "MPI_Allreduce");
  dv.range = {reduced[0], -reduced[1]};
  dv.nonFinite = bad;
  if (part.type() == VoxelType::F32) {
    float* v = part.mutableAs<float>();
    for (uint64_t i = 0; i < part.voxelCount(); ++i)
      if (!std::isfinite(v[i])) v[i] = float(dv.range.min);
  }
}

// The geometry rank 0 read, sent to all.
struct Header {
  int64_t dims[3];
  int type;
  float spacing[3], origin[3], direction[9];
  int sourceLength;
};

void broadcastGeometry(DistributedVolume& dv, MPI_Comm comm, int rank) {
  Header h{};
  if (rank == 0) {
    h = {{dv.whole.x, dv.whole.y, dv.whole.z}, int(dv.type), {}, {}, {}, int(dv.source.size())};
    std::copy(dv.spacing.begin(), dv.spacing.end(), h.spacing);
    std::copy(dv.origin.begin(), dv.origin.end(), h.origin);
    std::copy(dv.direction.begin(), dv.direction.end(), h.direction);
  }
  dist::checkMpi(MPI_Bcast(&h, int(sizeof h), MPI_BYTE, 0, comm), "MPI_Bcast");
  dv.whole = {h.dims[0], h.dims[1], h.dims[2]};
  dv.type = VoxelType(h.type);
  std::copy(h.spacing, h.spacing + 3, dv.spacing.begin());
  std::copy(h.origin, h.origin + 3, dv.origin.begin());
  std::copy(h.direction, h.direction + 9, dv.direction.begin());
  dv.source.resize(size_t(h.sourceLength));
  dist::checkMpi(MPI_Bcast(dv.source.data(), h.sourceLength, MPI_CHAR, 0, comm), "MPI_Bcast");
}

// The MPI type of a box of the whole volume's voxels, as bytes (a row of bytes per x run).
MPI_Datatype boxType(Dims whole, const dist::PartBox& b, size_t voxel) {
  const int sizes[3] = {int(whole.z), int(whole.y), int(size_t(whole.x) * voxel)};
  const int sub[3] = {int(b.dims.z), int(b.dims.y), int(size_t(b.dims.x) * voxel)};
  const int start[3] = {int(b.offset[2]), int(b.offset[1]), int(size_t(b.offset[0]) * voxel)};
  MPI_Datatype t;
  MPI_Type_create_subarray(3, sizes, sub, start, MPI_ORDER_C, MPI_BYTE, &t);
  MPI_Type_commit(&t);
  return t;
}

// Rank 0 sends every other rank its box; the others receive theirs into `part`.
void scatterParts(const Volume* whole, Volume& part, const DistributedVolume& dv,
                  const MpiSession& s) {
  MPI_Comm comm = dist::commOf(s);
  const size_t vs = voxelSize(dv.type);
  if (s.rank() != 0) {
    MPI_Datatype row;
    MPI_Type_contiguous(int(size_t(part.dims().x) * vs), MPI_BYTE, &row);
    MPI_Type_commit(&row);
    const int rows = int(part.dims().y * part.dims().z);
    const int rc = MPI_Recv(part.mutableData(), rows, row, 0, 0, comm, MPI_STATUS_IGNORE);
    MPI_Type_free(&row);
    dist::checkMpi(rc, "MPI_Recv");
    return;
  }
  std::vector<MPI_Request> sent;
  std::vector<MPI_Datatype> types;
  for (int r = 1; r < s.size(); ++r) {
    const auto& k = dv.bricks[size_t(r)];
    dist::Brick b{{k[0], k[1], k[2]}, {k[3], k[4], k[5]}};
    types.push_back(boxType(dv.whole, dist::partBoxOf(b, dv.whole, dv.ghost), vs));
    sent.emplace_back();
    dist::checkMpi(MPI_Isend(whole->data(), 1, types.back(), r, 0, comm, &sent.back()),
                   "MPI_Isend");
  }
  const int rc = MPI_Waitall(int(sent.size()), sent.data(), MPI_STATUSES_IGNORE);
  for (MPI_Datatype& t : types)
    MPI_Type_free(&t);
  dist::checkMpi(rc, "MPI_Waitall");
}

}  // namespace

namespace {

DistributedVolume fromMapped(const MpiSession& s, const OrientedView& view, int ghost,
                             const std::string& wholeIs) {
  const Volume& whole = view.voxels;
  MPI_Comm comm = dist::commOf(s);
  DistributedVolume dv;
  takeGeometry(dv, whole);
  dv.whole = view.loadedDims();  // the file's voxels may be stored in another axis order
  const dist::PartBox box = planPart(dv, s, ghost);
  auto part = std::make_shared<Volume>(collectively(comm, [&] {
    injectedFailure(s.rank(), whole.source);
    return dist::copyPart(view, box);
  }));
  reduceValues(dv, *part, comm);
  dv.part = part;
  dv.ranged = true;
  dv.reading = "ranged reads: each rank copied its part out of " + wholeIs;
  return dv;
}

DistributedVolume fromRoot(const MpiSession& s, const std::function<Volume()>& loadWhole,
                           int ghost) {
  MPI_Comm comm = dist::commOf(s);
  Volume whole;
  DistributedVolume dv;
  collectively(comm, [&] {
    if (s.rank() != 0) return;
    whole = loadWhole();
    whole.replaceNonFinite();  // (a loader that already did leaves none)
    takeGeometry(dv, whole);
  });
  broadcastGeometry(dv, comm, s.rank());
  const dist::PartBox box = planPart(dv, s, ghost);
  auto part = std::make_shared<Volume>(collectively(comm, [&] {
    injectedFailure(s.rank(), dv.source);
    if (s.rank() == 0) return dist::copyPart(whole, box);
    // every voxel comes in scatterParts
    Volume p = Volume::allocateForOverwrite(box.dims, dv.type, dv.source + " (part)");
    p.spacing = dv.spacing;
    p.direction = dv.direction;
    p.source = dv.source;
    for (size_t a = 0; a < 3; ++a)
      p.origin[a] = dv.origin[a] + float(box.offset[a]) * dv.spacing[a];
    return p;
  }));
  scatterParts(s.rank() == 0 ? &whole : nullptr, *part, dv, s);
  reduceValues(dv, *part, comm);
  dv.part = part;
  dv.reading = "rank 0 read the volume and sent each rank its part";
  return dv;
}

}  // namespace

DistributedVolume distributeVolume(const MpiSession& s, const PartReaders& readers, int ghost) {
  std::string refusal = "no memory-mapped view of it";
  if (readers.mapWhole) {
    std::optional<OrientedView> whole;
    try {
      whole = collectively(dist::commOf(s), readers.mapWhole);
    } catch (const Error& e) {
      // A view that cannot be made falls back to rank 0; a part that cannot be read (below)
      // fails the job.
      if (e.kind() != ErrorKind::BadInput) throw;
      refusal = e.what();
      // Every rank has the same reason: the note needs no "rank 0 of N: ".
      if (refusal.rfind("rank ", 0) == 0) refusal = refusal.substr(refusal.find(": ") + 2);
    }
    if (whole) return fromMapped(s, *whole, ghost, readers.mapWholeIs);
  }
  DistributedVolume dv = fromRoot(s, readers.loadWhole, ghost);
  dv.reading += " (not read in ranges: " + refusal + ")";
  return dv;
}

}  // namespace volcast
