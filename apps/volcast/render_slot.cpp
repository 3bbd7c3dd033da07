#include "render_slot.h"

namespace volcast::cli {

void RenderSlot::prepare(int64_t step) {
  std::shared_ptr<Volume> v = steps_.load(step, false);  // one bar (the movie's) on the terminal
  renderer_->setVolume(v);
  volume_ = std::move(v);
  RenderOptions tiny = options_;
  tiny.width = tiny.height = 1;
  if (tiny.mode == RenderMode::Iso) tiny.isoValue = float(volume_->valueRange().min);
  renderer_->render(Camera::orbit(*volume_, 0, 0), tf_, tiny);
}

}  // namespace volcast::cli
