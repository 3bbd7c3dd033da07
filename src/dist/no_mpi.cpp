// A build without MPI (VOLCAST_MPI off or MPI/IceT missing): the API is there and says so.
#include "volcast/distributed.h"
#include "volcast/error.h"

namespace volcast {

namespace {
[[noreturn]] void unavailable() {
  throw Error(ErrorKind::Runtime,
              "distributed rendering: this build has no MPI support (configure with "
              "VOLCAST_MPI=ON; needs libopenmpi-dev and IceT: bash scripts/setup.sh)");
}
}  // namespace

struct MpiSession::Impl {};
struct DistributedRenderer::State {};

bool distributedBuilt() noexcept {
  return false;
}
MpiSession::MpiSession() {
  unavailable();
}
MpiSession::MpiSession(MpiCommunicator) {
  unavailable();
}
MpiSession::~MpiSession() = default;
int MpiSession::rank() const noexcept {
  return 0;
}
int MpiSession::size() const noexcept {
  return 1;
}
int MpiSession::localRank() const noexcept {
  return 0;
}
int MpiSession::localSize() const noexcept {
  return 1;
}
DistributedVolume distributeVolume(const MpiSession&, const PartReaders&, int) {
  unavailable();
}
DistributedRenderer::DistributedRenderer(const MpiSession&, Backend) {
  unavailable();
}
DistributedRenderer::~DistributedRenderer() = default;
void DistributedRenderer::setVolume(std::shared_ptr<const DistributedVolume>) {
  unavailable();
}
Image DistributedRenderer::render(const Camera&, const TransferFunction&, const RenderOptions&,
                                  DistributedStats*) {
  unavailable();
}
std::string DistributedRenderer::backendName() const {
  unavailable();
}
std::string DistributedRenderer::deviceName() const {
  unavailable();
}
int bindLocalGpu(const MpiSession&) {
  unavailable();
}

}  // namespace volcast
