// The steps render, info and animate read: the demo phantom (one step), or a VolumeSeries of
// FILE... (one 3-D file is a series of one step).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "volcast/series.h"
#include "volcast/transfer_function.h"
#include "volume_source.h"

namespace volcast::cli {

class SourceSteps {
 public:
  // Reads step 0 (with a progress bar unless --quiet).
  static SourceSteps open(const VolumeSourceArgs& args);

  int64_t size() const noexcept { return series_ ? series_->size() : 1; }
  // "demo", "file", "list", "glob", "folder", "4-D nrrd", ...
  std::string kind() const { return series_ ? series_->kind() : "demo"; }
  std::string name(int64_t t) const;
  std::string file(int64_t t) const;  // the file step t is read from (empty for the demo)
  // Step t (any thread); NaN/Inf voxels replaced with a warning on stderr (their count in
  // *nonFinite). progress: the read's own bar (off where the command draws one bar for all).
  std::shared_ptr<Volume> load(int64_t t, bool progress = true,
                               uint64_t* nonFinite = nullptr) const;
  // The TF window of every frame: the TF's own, else the first step's value range (one window
  // for a whole series: no flicker from step to step; for one volume, its range as render's).
  std::pair<float, float> window(const TransferFunction& tf) const;
  // --time T checked against the steps (Usage error naming the flag).
  int64_t checkedStep(int64_t t, const std::string& flag) const;

 private:
  std::optional<VolumeSeries> series_;
  std::shared_ptr<Volume> demo_;
};

}  // namespace volcast::cli
