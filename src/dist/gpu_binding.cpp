// One GPU per rank: local rank mod the host's GPUs, chosen through CUDA_VISIBLE_DEVICES (as MPI
// launch wrappers do), so that src/cuda's renderers, which use device 0, get the rank's GPU.
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "volcast/distributed.h"

namespace volcast {

namespace {

// The GPUs this process may use: CUDA_VISIBLE_DEVICES's list when it is set (a scheduler's
// choice), else the driver's device files /dev/nvidia0, /dev/nvidia1, ...
std::vector<std::string> visibleGpus() {
  std::vector<std::string> ids;
  if (const char* v = std::getenv("CUDA_VISIBLE_DEVICES")) {
    std::stringstream in(v);
    std::string id;
    while (std::getline(in, id, ','))
      if (!id.empty()) ids.push_back(id);
    return ids;
  }
  std::error_code ec;
  int count = 0;
  const std::regex device("nvidia[0-9]+");
  for (const auto& e : std::filesystem::directory_iterator("/dev", ec)) {
    if (std::regex_match(e.path().filename().string(), device)) ++count;
  }
  for (int i = 0; i < count; ++i)
    ids.push_back(std::to_string(i));
  return ids;
}

}  // namespace

int bindLocalGpu(const MpiSession& session) {
  const std::vector<std::string> ids = visibleGpus();
  if (ids.empty()) return -1;
  const int pick = session.localRank() % int(ids.size());
  setenv("CUDA_VISIBLE_DEVICES", ids[size_t(pick)].c_str(), 1);
  return pick;
}

}  // namespace volcast
