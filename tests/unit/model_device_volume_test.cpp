// Volumes whose voxels live in device memory (Volume::wrapDevice, the Python module's CuPy path):
// the host never reads them -- the value range is the one given, float repair leaves them alone,
// and the CPU backend and the octree (skipping, bricks) refuse them with a message. The pointer
// here is not a device pointer at all: any host read would crash the test.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "accel/minmax_octree.h"
#include "volcast/error.h"
#include "volcast/renderer.h"

namespace volcast {
namespace {

Volume deviceVolume() {
  auto* notMemory = reinterpret_cast<std::byte*>(uintptr_t(0x10));
  Volume v = Volume::wrapDevice({8, 8, 8}, VoxelType::F32, nullptr, notMemory, {2.0, 5.0});
  v.source = "device array";
  return v;
}

TEST(DeviceVolume, TheHostNeverReadsItsVoxels) {
  Volume v = deviceVolume();
  EXPECT_EQ(v.memory(), VoxelMemory::CudaDevice);
  EXPECT_EQ(v.valueRange().min, 2.0);
  EXPECT_EQ(v.valueRange().max, 5.0);
  EXPECT_EQ(v.replaceNonFinite(), 0u);
  EXPECT_EQ(Volume::allocate({2, 2, 2}, VoxelType::U8).memory(), VoxelMemory::Host);
}

// The kind and message of what f throws ("none" when it throws nothing).
template <class F>
std::pair<ErrorKind, std::string> errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return {e.kind(), e.what()};
  }
  return {ErrorKind::Runtime, "none"};
}

TEST(DeviceVolume, CpuBackendAndOctreeRefuseIt) {
  const auto v = std::make_shared<Volume>(deviceVolume());
  const auto [kind, message] = errorOf([&] { Renderer::create(Backend::Cpu)->setVolume(v); });
  EXPECT_EQ(kind, ErrorKind::Usage);
  EXPECT_NE(message.find("device array: voxels in device memory"), std::string::npos) << message;
  EXPECT_NE(errorOf([&] { accel::MinMaxOctree::build(*v); }).second.find("ess none"),
            std::string::npos);
}

}  // namespace
}  // namespace volcast
