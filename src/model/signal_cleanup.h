// Temporary output files removed when SIGINT, SIGTERM or SIGHUP ends the process: a fixed table
// of paths the handler unlinks (async-signal-safe calls only) before re-raising the signal with
// its default action. The handlers are installed at the first registration, for signals whose
// disposition is still the default (a program's own handlers are left alone).
#pragma once

namespace volcast::detail {

// The slot to unregister later, or -1 when the table is full (the file is then not cleaned up
// on a signal, only on failure).
int registerTempFile(const char* path) noexcept;
void unregisterTempFile(int slot) noexcept;

}  // namespace volcast::detail
