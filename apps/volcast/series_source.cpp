#include "series_source.h"

#include "volcast/error.h"
#include "volcast/phantom.h"

namespace volcast::cli {

SourceSteps SourceSteps::open(const VolumeSourceArgs& a) {
  SourceSteps s;
  if (a.files.empty() && a.file.empty()) {
    s.demo_ = std::make_shared<Volume>(sheppLogan(a.demoSize));
    return s;
  }
  s.series_ = VolumeSeries::open(a.files.empty() ? std::vector<std::string>{a.file} : a.files,
                                 loadOptionsFor(a));
  return s;
}

std::string SourceSteps::name(int64_t t) const {
  return series_ ? series_->stepName(t) : demo_->source;
}

std::string SourceSteps::file(int64_t t) const {
  return series_ ? series_->stepFile(t) : "";
}

std::shared_ptr<Volume> SourceSteps::load(int64_t t, bool progress, uint64_t* nonFinite) const {
  if (nonFinite) *nonFinite = 0;
  if (!series_) return demo_;
  uint64_t bad = 0;
  auto v = series_->load(t, &bad, progress);
  warnNonFinite(v->source, bad);
  if (nonFinite) *nonFinite = bad;
  return v;
}

std::pair<float, float> SourceSteps::window(const TransferFunction& tf) const {
  if (tf.window) return *tf.window;
  if (!series_) return tf.resolveWindow(*demo_);
  const ValueRange r = series_->firstStepRange();
  float lo = float(r.min), hi = float(r.max);
  if (!(hi > lo)) hi = lo + 1.0f;  // as TransferFunction::resolveWindow does for one volume
  return {lo, hi};
}

int64_t SourceSteps::checkedStep(int64_t t, const std::string& flag) const {
  if (t < 0 || t >= size()) {
    throw Error(ErrorKind::Usage,
                flag + ": expected a time step 0 to " + std::to_string(size() - 1) + " (" + kind() +
                    " of " + std::to_string(size()) + " steps), found " + std::to_string(t));
  }
  return t;
}

}  // namespace volcast::cli
