// The volume's value histogram, sent to the page once for the TF editor's backdrop.
#pragma once

#include <cstdint>
#include <vector>

#include "volcast/volume.h"

namespace volcast::web {

struct Histogram {
  double lo = 0, hi = 1;  // stored-value range the bins span (the volume's min and max)
  std::vector<uint64_t> counts;
};

// bins equal-width bins over [min, max] of the stored values (non-finite values are skipped).
Histogram computeHistogram(const Volume& volume, int bins = 256);

}  // namespace volcast::web
