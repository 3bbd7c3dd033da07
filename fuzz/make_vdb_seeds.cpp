// Writes the OpenVDB seeds of the fuzz corpus (fuzz/corpus/vdb/): small float, double and int32
// grids, sparse voxels and an active tile, saved compressed (zip, active mask; uncompressed
// files exceed the fuzzers' 64 KiB inputs) and as half floats. The
// files are committed; rebuild them with
//   g++ -std=c++17 fuzz/make_vdb_seeds.cpp $(pkg-config --cflags Imath) -lopenvdb -ltbb \
//       -lImath-3_1 -o /tmp/mk && /tmp/mk fuzz/corpus/vdb
#include <openvdb/openvdb.h>

#include <string>

namespace {

template <class GridT>
typename GridT::Ptr grid(typename GridT::ValueType base, bool tile) {
  auto g = GridT::create(typename GridT::ValueType(0));
  g->setName("density");
  auto acc = g->getAccessor();
  for (int i = 0; i < 40; ++i)
    acc.setValue(openvdb::Coord(i % 7, (i * 3) % 11, i / 4), base + typename GridT::ValueType(i));
  if (tile) g->tree().addTile(1, openvdb::Coord(64, 0, 0), base, true);  // 8^3 active voxels
  g->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
  return g;
}

void write(const std::string& path, openvdb::GridBase::Ptr g, uint32_t compression) {
  openvdb::io::File f(path);
  f.setCompression(compression);
  f.write({g});
  f.close();
}

}  // namespace

int main(int argc, char** argv) {
  openvdb::initialize();
  const std::string dir = argc > 1 ? argv[1] : ".";
  using openvdb::io::COMPRESS_ACTIVE_MASK;
  using openvdb::io::COMPRESS_ZIP;
  write(dir + "/float-zip-mask.vdb", grid<openvdb::FloatGrid>(2.5f, true),
        COMPRESS_ZIP | COMPRESS_ACTIVE_MASK);
  write(dir + "/double-mask.vdb", grid<openvdb::DoubleGrid>(3.0, true), COMPRESS_ACTIVE_MASK);
  write(dir + "/int32-zip.vdb", grid<openvdb::Int32Grid>(7, false), COMPRESS_ZIP);
  auto half = grid<openvdb::FloatGrid>(0.25f, true);
  half->setSaveFloatAsHalf(true);
  write(dir + "/float-half.vdb", half, COMPRESS_ACTIVE_MASK);
  return 0;
}
