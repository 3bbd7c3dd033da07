// A time series of volumes, read a step at a time: a list of files, a glob pattern, a folder of
// numbered files (any readable format), or one 4-D file (NIfTI with dim[4] > 1, NRRD with a time
// axis, MetaImage with NDims = 4; only the step's bytes are read). Every step must have step 0's
// dims and voxel type; a step that differs is refused naming its file and the field.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "volcast/io.h"
#include "volcast/volume.h"

namespace volcast {

class VolumeSeries {
 public:
  // inputs: several files (one step each, in the order given), or one path: a 4-D file, a
  // folder of numbered files (not a DICOM or vtk.js folder), a pattern with * ? or [ ] (matches
  // in natural order: step_2 before step_10), or a 3-D file (a series of one step). options
  // apply to every step (raw parameters included). Paths are checked here (missing files,
  // folders without numbered volumes); step 0 is read to know the dims and type.
  static VolumeSeries open(const std::vector<std::string>& inputs, const LoadOptions& options = {});

  int64_t size() const noexcept;  // steps, >= 1
  // "file", "list", "glob", "folder", or "4-D nifti" / "4-D nrrd" / "4-D metaimage".
  const std::string& kind() const noexcept;
  // What step t is read from, for messages: its file, or "FILE, step T" in a 4-D file.
  std::string stepName(int64_t t) const;
  // The file step t is read from (a 4-D file: that file).
  const std::string& stepFile(int64_t t) const;
  Dims dims() const noexcept;  // of every step
  VoxelType type() const noexcept;
  // Step 0's value range (read by open()): a series' default TF window, one for all steps.
  ValueRange firstStepRange() const noexcept;

  // Reads step t (0 <= t < size(); any thread, several at once). NaN/Inf voxels of float steps
  // are replaced as loadVolume's callers do (their count in *nonFinite). Notes are printed once
  // for the series (a note every step repeats is shown for the first), unless options.notes.
  // progress: this read's own bar, when options.progress allows one (off where the caller draws
  // one bar for many steps, or reads on another thread).
  std::shared_ptr<Volume> load(int64_t t, uint64_t* nonFinite = nullptr,
                               bool progress = true) const;

  struct Impl;

 private:
  explicit VolumeSeries(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace volcast
