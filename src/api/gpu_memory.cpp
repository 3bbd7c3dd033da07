// GPU memory options, their parsing and reports.
#include "volcast/gpu_memory.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "api/residency.h"
#include "volcast/error.h"

namespace volcast {

void GpuMemoryOptions::validate() const {
  const bool pow2 = brickSize >= 8 && brickSize <= 256 && (brickSize & (brickSize - 1)) == 0;
  if (!pow2) {
    throw Error(ErrorKind::Usage,
                "GPU memory: brick size: expected a power of two in 8..256, "
                "found " +
                    std::to_string(brickSize));
  }
  if (budgetBytes && *budgetBytes == 0) {
    throw Error(ErrorKind::Usage, "GPU memory: budget: expected a positive byte count, found 0");
  }
  if (threads < 0 || threads > 1024) {
    throw Error(ErrorKind::Usage,
                "GPU memory: threads: expected 0 (all) .. 1024, found " + std::to_string(threads));
  }
}

std::optional<uint64_t> parseGpuMemoryBudget(std::string_view text, std::string_view flag) {
  std::string t(text);
  for (char& c : t)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  if (t == "auto") return std::nullopt;
  auto bad = [&]() -> std::optional<uint64_t> {
    throw Error(ErrorKind::Usage, std::string(flag) +
                                      ": expected auto or a byte count (e.g. 2000000000, 512M, "
                                      "1.5G, 8GiB), found '" +
                                      std::string(text) + "'");
  };
  size_t end = 0;
  double v = 0;
  try {
    v = std::stod(t, &end);
  } catch (...) {
    return bad();
  }
  std::string unit = t.substr(end);
  while (!unit.empty() && unit.front() == ' ')
    unit.erase(unit.begin());
  double scale = 1;
  if (unit.empty() || unit == "b") {
    scale = 1;
  } else if (unit == "k" || unit == "kb" || unit == "kib") {
    scale = 1024.0;
  } else if (unit == "m" || unit == "mb" || unit == "mib") {
    scale = 1024.0 * 1024;
  } else if (unit == "g" || unit == "gb" || unit == "gib") {
    scale = 1024.0 * 1024 * 1024;
  } else if (unit == "t" || unit == "tb" || unit == "tib") {
    scale = 1024.0 * 1024 * 1024 * 1024;
  } else {
    return bad();
  }
  const double bytes = v * scale;
  if (!std::isfinite(bytes) || bytes < 1 || bytes > 1.8e19) return bad();
  return uint64_t(std::llround(bytes));
}

std::string formatBytes(uint64_t bytes) {
  char buf[48];
  const double b = double(bytes);
  if (b >= 1024.0 * 1024 * 1024) {
    std::snprintf(buf, sizeof buf, "%.2f GiB", b / (1024.0 * 1024 * 1024));
  } else if (b >= 1024.0 * 1024) {
    std::snprintf(buf, sizeof buf, "%.1f MiB", b / (1024.0 * 1024));
  } else if (b >= 1024.0) {
    std::snprintf(buf, sizeof buf, "%.1f KiB", b / 1024.0);
  } else {
    std::snprintf(buf, sizeof buf, "%llu B", (unsigned long long)bytes);
  }
  return buf;
}

std::string ResidencyReport::describe() const {
  std::string s =
      "GPU memory: volume " + formatBytes(volumeBytes) + ", budget " + formatBytes(budgetBytes) +
      (budgetFromFreeMemory ? " (a fraction of the " + formatBytes(freeBytes) + " free)" : "");
  if (!bricked) return s + ": in core (" + reason + ")";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                ": rendering from bricks (%s): %u bricks of %d^3 (apron %d), a pool of %u slots "
                "(%s on the GPU)",
                reason.c_str(), bricks, brickSize, apron, slots, formatBytes(poolBytes).c_str());
  return s + buf;
}

std::string BrickedFrameReport::describe() const {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "bricks: %u needed, %u resident before, %u uploaded (%s, %.2f ms copy = %.1f GB/s, "
      "pack %.2f ms), %u evicted; %d pass%s%s%s; plan %.2f ms, kernels %.2f ms",
      needed, cacheHits, uploaded, formatBytes(uploadBytes).c_str(), copyMs, copyGBps(), packMs,
      evicted, passes, passes == 1 ? "" : "es",
      multiPass ? (" in " + std::to_string(chunks) + " chunks (front to back)").c_str() : "",
      stoppedEarly ? ", stopped early (all rays done)" : "", planMs, kernelMs);
  std::string s = buf;
  if (cleanupPasses) s += ", " + std::to_string(cleanupPasses) + " clean-up passes";
  if (apronGrown) s += ", apron widened (pool rebuilt)";
  return s;
}

const ResidencyReport* residencyOf(const Renderer& renderer) noexcept {
  const auto* r = dynamic_cast<const ResidencyAware*>(&renderer);
  return r ? r->residency() : nullptr;
}

const BrickedFrameReport* lastBrickedFrame(const Renderer& renderer) noexcept {
  const auto* r = dynamic_cast<const ResidencyAware*>(&renderer);
  return r ? r->lastBrickedFrame() : nullptr;
}

}  // namespace volcast
