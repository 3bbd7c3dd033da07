// An OpenVDB file's layout, checked before OpenVDB reads any of it. OpenVDB trusts what a file
// says: a string length becomes a multi-gigabyte allocation, a stored block size a heap overflow
// (OpenVDB 10 reads an uncompressed block's stated length into a buffer sized for the node).
// Here every length, count, offset and block size is checked against the bytes the file has and
// against the node it belongs to: the header, the file and grid metadata, the grid descriptors,
// and for the grid to be read its transform, its whole tree topology and every leaf's values.
// What OpenVDB then allocates is bounded by the file's size (a node is allocated only as its
// masks are read, and each was seen to be there). Throws BadInput naming the file, the field,
// what was expected and what was found.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace volcast::io {

struct VdbGridEntry {
  std::string name, type;  // type as stored ("Tree_float_5_4_3_HalfFloat")
  bool instance = false;   // shares another grid's tree (no tree of its own)
  std::size_t begin = 0;   // its descriptor
  std::size_t end = 0;     // the byte after its data
};

struct VdbLayout {
  std::size_t headerEnd = 0;  // after the file metadata: where the grid count is
  std::vector<VdbGridEntry> grids;
};

// The header, the file metadata and every grid's descriptor (and, in files without grid offsets,
// each grid up to the first one that is not a scalar float, double or int32 grid).
VdbLayout readVdbLayout(std::span<const std::byte> bytes, const std::string& file);

// A scalar grid volcast can read: float, double or int32 with the standard 5-4-3 tree.
bool isScalarVdbGrid(const VdbGridEntry& grid);

// Checks one scalar grid through to its last leaf's values.
void checkVdbGrid(std::span<const std::byte> bytes, const VdbGridEntry& grid,
                  const std::string& file);

// The file with only that grid (its descriptor's offsets moved to match), for io::Stream.
std::string vdbWithOneGrid(std::span<const std::byte> bytes, const VdbLayout& layout,
                           const VdbGridEntry& grid);

}  // namespace volcast::io
