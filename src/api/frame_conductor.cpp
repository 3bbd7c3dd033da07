#include "api/frame_conductor.h"

#include <chrono>
#include <utility>

#include "model/frame_setup.h"
#include "model/stopwatch.h"
#include "volcast/error.h"

namespace volcast {

FrameConductor::FrameConductor(std::unique_ptr<Stage2Target> target) : target_(std::move(target)) {}

void FrameConductor::setVolume(std::shared_ptr<const Volume> volume) {
  volume_.reset();  // until the target has taken the new one
  skipping_.reset(volume.get());
  target_->setVolume(volume, skipping_);
  volume_ = std::move(volume);
}

Image FrameConductor::render(const Camera& camera, const TransferFunction& tf,
                             const RenderOptions& options, RenderStats* stats) {
  if (!volume_) throw Error(ErrorKind::Usage, "render: setVolume was not called");
  FrameWork work;
  work.start = Clock::now();
  work.volume = volume_.get();
  work.skipping = &skipping_;
  work.options = options;
  work.options.validate();
  const FrameNeeds needs = target_->prepare(work.options, skipping_);
  setUpFrame(camera, tf, work);
  runStage1(needs, work);

  RenderStats st;
  Image image = target_->render(work, st);
  st.totalMs = msSince(work.start);
  // A streaming frame's own clock is the whole render's.
  if (!st.streaming.schedule.empty()) st.streaming.frameMs = st.totalMs;
  st.backend = target_->backendName();
  st.device = target_->deviceName();
  if (stats) *stats = std::move(st);
  return image;
}

void FrameConductor::setUpFrame(const Camera& camera, const TransferFunction& tf, FrameWork& work) {
  const auto t0 = Clock::now();
  work.frame = makeFrameParams(*volume_, camera, tf, work.options);
  work.table = bakeTransferTable(tf, work.options);
  work.setupMs = msSince(t0);
}

void FrameConductor::runStage1(const FrameNeeds& needs, FrameWork& work) {
  if (!needs.ranges && !needs.lists) return;
  const auto t0 = Clock::now();
  work.ranges = &skipping_.ranges(work.table, work.frame.march);
  if (needs.lists) {
    accel::WorklistBuildOptions wo;
    wo.mode = work.options.ess;
    wo.threads = work.options.threads;
    work.listStats = skipping_.buildLists(work.frame, *work.ranges, wo);
    work.lists = &skipping_.lists();
  }
  work.stage1Ms = msSince(t0);
}

}  // namespace volcast
