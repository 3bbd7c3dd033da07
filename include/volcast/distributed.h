// Data-parallel rendering over MPI (docs/distributed.md): the volume is split into one brick
// per rank (a k-d split of its cells), each rank renders its brick's share of the samples with
// a local Renderer (RenderOptions::part), and IceT composites the images in the view's
// visibility order onto rank 0. The image is the single-process image (within 1/255 with early
// termination off; with it on, each rank stops on its own, and a pixel differs by at most
// 1 - the threshold). Every function here is collective: all ranks call it, in the same order.
// Built with VOLCAST_MPI (distributedBuilt()); without it, these throw a Runtime error.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "volcast/camera.h"
#include "volcast/image.h"
#include "volcast/io.h"
#include "volcast/mapped_volume.h"
#include "volcast/render_options.h"
#include "volcast/renderer.h"
#include "volcast/transfer_function.h"
#include "volcast/volume.h"

namespace volcast {

bool distributedBuilt() noexcept;
// Whether an MPI launcher (mpirun, mpiexec, srun) started this process.
bool launchedUnderMpi() noexcept;

// A communicator of the caller's, by its Fortran handle (MPI_Comm_c2f(comm), or mpi4py's
// comm.py2f()): this header needs no <mpi.h>. volcast/distributed_mpi.h makes one from an
// MPI_Comm.
struct MpiCommunicator {
  int fortranHandle = 0;
};

// MPI for the life of the object. MpiSession(): over MPI_COMM_WORLD (MPI_Init unless already
// done, and then MPI_Finalize at the end; one per process). MpiSession(comm): over a
// communicator of the caller's (a group of the ranks: several renderings side by side), once
// MPI is initialised; its owner finalises MPI. Both work on a duplicate of the communicator, so
// volcast's messages never meet the caller's.
class MpiSession {
 public:
  MpiSession();
  explicit MpiSession(MpiCommunicator comm);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const noexcept;
  int size() const noexcept;
  int localRank() const noexcept;  // among the session's ranks on this host (GPU binding)
  int localSize() const noexcept;
  struct Impl;
  Impl& impl() const noexcept { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// Ghost layers of voxels a part needs around its cells for frames like `options` (trilinear
// reads, gradients; the isosurface's look-behind step).
int ghostLayersFor(const RenderOptions& options);

// One rank's share of a volume: its voxels (the brick's cells and ghost layers), where they sit,
// and the whole volume's geometry and value range.
struct DistributedVolume {
  std::shared_ptr<const Volume> part;
  VolumePart lattice;
  Dims whole;
  VoxelType type = VoxelType::U8;
  std::array<float, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  std::array<float, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::string source;
  ValueRange range;        // the whole volume's (finite values)
  uint64_t nonFinite = 0;  // NaN/Inf voxels of the whole volume, replaced by its minimum
  int ghost = 0;           // the ghost layers read
  bool ranged = false;     // each rank read only its part (else rank 0 read and sent them)
  std::string reading;     // how the parts were read (and why not in ranges), for messages
  std::vector<std::array<int64_t, 6>> bricks;  // every rank's cells lo.xyz, hi.xyz

  // A volume with the whole's dimensions and geometry and no voxels (Camera::orbit, worldBox).
  Volume wholeGeometry() const;
  // A TF's window when it sets none: the whole volume's value range (widened as
  // TransferFunction::resolveWindow widens an empty one).
  std::pair<float, float> defaultWindow() const;
};

// Where the parts come from. mapWhole (may be empty) gives every rank the same lazily read view
// of the whole volume (a memory-mapped raw or NRRD file): each rank then copies out only its
// part (ranged reads). When there is none, or it throws BadInput (a format or encoding that
// cannot be mapped), rank 0 runs loadWhole and sends each rank its part.
struct PartReaders {
  std::function<OrientedView()> mapWhole;  // a Volume, or a file's voxels the loader reorients
  std::function<Volume()> loadWhole;
  std::string mapWholeIs = "the memory-mapped file";  // for DistributedVolume::reading
};

// The readers of a volume file in any format loadVolume reads: mapWhole where the file can be
// read in ranges (raw with options.raw, or an uncompressed NRRD or .nii that mapNrrdOriented or
// mapNiftiOriented takes; the format not forced to another), loadWhole always. No MPI.
PartReaders fileReaders(const std::string& path, const LoadOptions& options);

// Collective: a failure on any rank ends it on every rank with the same Error (the message
// names the rank). DistributedVolume::reading says which way the parts came.
DistributedVolume distributeVolume(const MpiSession& session, const PartReaders& readers,
                                   int ghost);

struct DistributedStats {
  int ranks = 0;
  double totalMs = 0;          // render() on rank 0, wall
  double renderMsMax = 0;      // the slowest rank's local render
  double renderMsMin = 0;      // the fastest rank's
  double compositeWallMs = 0;  // rank 0, from the agreed layers to the composited image
  double icetMs = 0;           // rank 0: all of icetCompositeImage (ICET_TOTAL_DRAW_TIME)
  double icetCompositeMs = 0;  // rank 0: its exchanges and blending (ICET_COMPOSITE_TIME)
  double finishMs = 0;         // rank 0: MIP classification and background
  uint64_t bytesSentMax = 0;   // the most any rank sent while compositing
  uint64_t bytesSentTotal = 0;
  std::string strategy;  // IceT's single-image strategy
  RenderStats local;     // rank 0's own render
};

class DistributedRenderer {
 public:
  // The backend renders each rank's part (CUDA: the rank's local GPU, see bindLocalGpu).
  DistributedRenderer(const MpiSession& session, Backend backend);
  ~DistributedRenderer();
  DistributedRenderer(const DistributedRenderer&) = delete;
  DistributedRenderer& operator=(const DistributedRenderer&) = delete;

  void setVolume(std::shared_ptr<const DistributedVolume> volume);
  // The composited image on rank 0; an empty Image on the other ranks. The TF's window defaults
  // to the whole volume's range; options.threads 0 shares the host's cores among its ranks.
  Image render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
               DistributedStats* stats = nullptr);
  std::string backendName() const;
  std::string deviceName() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// CUDA: each rank uses GPU (local rank mod GPUs on its host), so ranks share GPUs round-robin
// when there are more ranks than GPUs. Works through CUDA_VISIBLE_DEVICES, so it must run before
// the process's first CUDA call (DistributedRenderer calls it); returns the GPU chosen, -1 when
// the host has none.
int bindLocalGpu(const MpiSession& session);

}  // namespace volcast
