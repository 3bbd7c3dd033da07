// The readers' progress bar is the project's one bar (volcast/progress.h).
#pragma once

#include "volcast/progress.h"

namespace volcast::io {
using Progress = ProgressBar;
}  // namespace volcast::io
