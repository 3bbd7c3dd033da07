// VolumeSeries (volcast/series.h): what a series is made of, and reading one step.
#include "volcast/series.h"

#include <cstdio>
#include <mutex>
#include <optional>
#include <set>

#include "io/load_context.h"
#include "io/time_steps.h"
#include "series/series_inputs.h"
#include "volcast/error.h"

namespace volcast {

struct VolumeSeries::Impl {
  std::string kind;
  LoadOptions options;
  std::vector<std::string> files;          // one per step (not 4-D)
  std::optional<io::TimeStepLayout> four;  // a 4-D file: files[0] is its path
  int64_t steps = 1;
  Dims dims;
  VoxelType type = VoxelType::U8;
  mutable std::mutex notesMutex;
  mutable std::set<std::string> notesSeen;
  // Step 0, read by open(): held for the first load(0) (one read for open + load), then reused
  // only while a caller holds it.
  mutable std::mutex step0Mutex;
  mutable std::shared_ptr<Volume> step0Held;
  mutable std::weak_ptr<Volume> step0;
  uint64_t step0NonFinite = 0;
  ValueRange step0Range;

  Volume read(int64_t t, const LoadOptions& o) const;
  void checkStep(const Volume& v, int64_t t, const std::string& name) const;
  void report(const std::vector<std::string>& notes, const std::string& file) const;
};

namespace {

std::string dimsText(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

}  // namespace

Volume VolumeSeries::Impl::read(int64_t t, const LoadOptions& o) const {
  if (!four) return loadVolume(files[std::size_t(t)], o);
  const io::LoadContext ctx(o, files[0]);
  return io::readTimeStep(*four, t, ctx);
}

void VolumeSeries::Impl::checkStep(const Volume& v, int64_t t, const std::string& name) const {
  if (t == 0) return;
  const std::string as = " (as step 0, " + files[0] + ")";
  if (v.dims() != dims) throwBadInput(name, "dims", dimsText(dims) + as, dimsText(v.dims()));
  if (v.type() != type) {
    throwBadInput(name, "type", std::string(toString(type)) + as, std::string(toString(v.type())));
  }
}

// Each note once per series: a note every step repeats (a type conversion) is shown for the
// first step only; the key is the note without its file.
void VolumeSeries::Impl::report(const std::vector<std::string>& notes,
                                const std::string& file) const {
  const std::lock_guard lock(notesMutex);
  for (const std::string& n : notes) {
    const std::string key = n.rfind(file + ": ", 0) == 0 ? n.substr(file.size() + 2) : n;
    if (options.notes) {
      options.notes->push_back(n);
    } else if (notesSeen.insert(key).second) {
      std::fprintf(stderr, "volcast: note: %s\n", n.c_str());
    }
  }
}

VolumeSeries VolumeSeries::open(const std::vector<std::string>& inputs,
                                const LoadOptions& options) {
  auto impl = std::make_shared<Impl>();
  series::SeriesInputs in = series::expandSeriesInputs(inputs);
  impl->kind = in.kind;
  impl->files = std::move(in.files);
  impl->options = options;
  impl->steps = int64_t(impl->files.size());
  if (impl->kind == "file") {
    const std::string& path = impl->files[0];
    const io::LoadContext ctx(impl->options, path);
    if (auto four = io::probeTimeSteps(path, detectVolumeFormat(path, options), ctx)) {
      impl->kind = "4-D " + four->format;
      impl->steps = four->steps;
      impl->four = std::move(four);
    }
  }
  VolumeSeries series(impl);
  const std::shared_ptr<Volume> first = series.load(0, &impl->step0NonFinite);
  impl->dims = first->dims();
  impl->type = first->type();
  impl->step0 = first;
  impl->step0Held = first;
  impl->step0Range = first->valueRange();
  return series;
}

int64_t VolumeSeries::size() const noexcept {
  return impl_->steps;
}

const std::string& VolumeSeries::kind() const noexcept {
  return impl_->kind;
}

std::string VolumeSeries::stepName(int64_t t) const {
  if (impl_->four) return impl_->files[0] + ", step " + std::to_string(t);
  return stepFile(t);
}

const std::string& VolumeSeries::stepFile(int64_t t) const {
  return impl_->files[impl_->four ? 0 : std::size_t(t)];
}

Dims VolumeSeries::dims() const noexcept {
  return impl_->dims;
}

VoxelType VolumeSeries::type() const noexcept {
  return impl_->type;
}

ValueRange VolumeSeries::firstStepRange() const noexcept {
  return impl_->step0Range;
}

std::shared_ptr<Volume> VolumeSeries::load(int64_t t, uint64_t* nonFinite, bool progress) const {
  const Impl& s = *impl_;
  if (t < 0 || t >= s.steps) {
    throw Error(ErrorKind::Usage, s.files[0] + ": time step: expected 0 to " +
                                      std::to_string(s.steps - 1) + ", found " + std::to_string(t));
  }
  if (t == 0) {
    const std::lock_guard lock(s.step0Mutex);
    std::shared_ptr<Volume> cached = std::move(s.step0Held);
    if (!cached) cached = s.step0.lock();
    if (cached) {
      if (nonFinite) *nonFinite = s.step0NonFinite;  // replaced when open() read it
      return cached;
    }
  }
  std::vector<std::string> notes;
  LoadOptions o = s.options;
  o.notes = &notes;
  o.progress = o.progress && progress;
  const std::string name = stepName(t);
  auto v = std::make_shared<Volume>(s.read(t, o));
  s.report(notes, s.four ? s.files[0] : name);
  s.checkStep(*v, t, name);
  v->source = name;
  const uint64_t bad = v->replaceNonFinite();
  if (nonFinite) *nonFinite = bad;
  return v;
}

}  // namespace volcast
