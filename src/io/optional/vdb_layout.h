// Checks an OpenVDB file's layout before OpenVDB reads it: the header, the file and grid
// metadata, the grid descriptors and their offsets, every length and count against the bytes
// the file has. OpenVDB trusts these (a string length read from a corrupt file becomes a
// multi-gigabyte allocation); after this check what it allocates is bounded by the file's
// size (tree nodes are allocated only as their masks are read). Throws BadInput naming the
// file, the field, what was expected and found.
#pragma once

#include <cstddef>
#include <span>
#include <string>

namespace volcast::io {

void checkVdbLayout(std::span<const std::byte> bytes, const std::string& file);

}  // namespace volcast::io
