// `--mmap` volumes stay memory-mapped while they render, and another process may truncate the
// file meanwhile: touching a page past the new end raises SIGBUS. This guard answers such a
// fault inside a registered mapping by mapping zero pages over the rest of it (so the render
// finishes on zeros instead of crashing) and marks the mapping; checkMappedFilesIntact() then
// fails with BadInput naming the file, before anything is written. A SIGBUS elsewhere goes to
// the previous handler (or the default action) as before. No longjmp, no locks in the handler.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace volcast::io {

// Returns a slot for unguardMapping, or -1 when the table is full (then unguarded).
int guardMapping(const void* base, std::size_t size, const std::string& path);
void unguardMapping(int slot) noexcept;

}  // namespace volcast::io
