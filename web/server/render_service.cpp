#include "server/render_service.h"

#include <algorithm>

#include "volcast/error.h"

namespace volcast::web {

struct RenderService::Client {
  uint64_t id = 0;
  ViewState state;
  uint64_t version = 1, renderedVersion = 0;  // state changes vs. the last frame's
  bool renderedFinal = false;                 // the last frame was full quality
  bool inFlight = false;  // a frame was handed over and has not left the socket yet
  bool closed = false;
  bool finalNext = false;      // the next frame is a full-quality one, no coarse one first
  Clock::time_point restAt{};  // before this the view counts as moving
  uint64_t inputSeq = 0, frames = 0;
  double cost = -1;  // ms per million (pixels / step), measured on this client's frames
  Deliver deliver;
  Report report;
};

struct RenderService::Job {
  std::shared_ptr<Client> client;
  ViewState state;
  uint64_t version = 0, inputSeq = 0, frame = 0;
  bool final = false;
  int scale = 1;
};

namespace {
bool changesSomething(const StateUpdate& u) {
  return u.azimuth || u.elevation || u.distance || u.pan || u.projection || u.fov || u.size ||
         u.mode || u.step || u.iso || u.shading || u.clipMin || u.clipMax || u.tf || u.time;
}

// A series step and the renderer that has it (prepared on the prefetch thread).
struct ServiceSlot final : StepSlot {
  ServiceSlot(const TimeSeries& s, std::unique_ptr<Renderer> r)
      : series(s), renderer(std::move(r)) {}
  void prepare(int64_t step) override {
    std::shared_ptr<const Volume> v = series.load(step);
    renderer->setVolume(v);
    volume = std::move(v);
  }
  const TimeSeries& series;
  std::unique_ptr<Renderer> renderer;
  std::shared_ptr<const Volume> volume;
};

double costUnits(int width, int height, float step) {
  return double(width) * double(height) / double(step) / 1e6;
}
}  // namespace

RenderService::RenderService(std::shared_ptr<const Volume> volume,
                             std::unique_ptr<Renderer> renderer, RenderSettings settings,
                             TimeSeries series)
    : volume_(std::move(volume)),
      renderer_(std::move(renderer)),
      series_(std::move(series)),
      settings_(settings),
      defaultTf_(TransferFunction::preset("grayscale")) {
  if (!volume_ || volume_->empty()) throw Error(ErrorKind::Usage, "serve: no volume");
  if (!renderer_) throw Error(ErrorKind::Usage, "serve: no renderer");
  backend_ = renderer_->backendName();
  device_ = renderer_->deviceName();
  if (series_.steps > 1) {
    if (!series_.load || !series_.makeRenderer) {
      throw Error(ErrorKind::Usage, "serve: a series needs its loader and a second renderer");
    }
    prefetcher_ = std::make_unique<SeriesPrefetcher>(
        std::make_unique<ServiceSlot>(series_, std::move(renderer_)),
        std::make_unique<ServiceSlot>(series_, series_.makeRenderer()));
  } else {
    renderer_->setVolume(volume_);
  }
  thread_ = std::thread([this] { loop(); });
}

RenderService::~RenderService() {
  stop();
}

void RenderService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

uint64_t RenderService::addClient(ViewState initial, Deliver deliver, Report report) {
  auto c = std::make_shared<Client>();
  c->state = std::move(initial);
  c->deliver = std::move(deliver);
  c->report = std::move(report);
  std::lock_guard lock(mutex_);
  c->id = nextId_++;
  c->restAt = Clock::now();
  c->cost = globalCost_;
  clients_[c->id] = c;
  stats_.clients = clients_.size();
  wake_.notify_all();
  return c->id;
}

void RenderService::removeClient(uint64_t id) {
  std::lock_guard lock(mutex_);
  const auto it = clients_.find(id);
  if (it == clients_.end()) return;
  it->second->closed = true;  // a frame being rendered for it is dropped when done
  clients_.erase(it);
  stats_.clients = clients_.size();
}

void RenderService::removeAllClients() {
  std::lock_guard lock(mutex_);
  for (auto& [id, c] : clients_)
    c->closed = true;
  clients_.clear();
  stats_.clients = 0;
}

void RenderService::update(uint64_t id, const ClientMessage& m) {
  std::lock_guard lock(mutex_);
  const auto it = clients_.find(id);
  if (it == clients_.end()) return;
  Client& c = *it->second;
  applyUpdate(c.state, m.update);  // throws, changing nothing, on a refused result
  // Every message is answered by a frame that shows it. One without changes and not
  // interactive (the end of a gesture) asks for the full-quality frame straight away.
  ++c.version;
  c.finalNext = !m.interactive && !changesSomething(m.update);
  c.inputSeq = std::max(c.inputSeq, m.seq);
  const auto now = Clock::now();
  c.restAt =
      m.interactive ? now + std::chrono::microseconds(int64_t(settings_.refineDelayMs * 1e3)) : now;
  wake_.notify_all();
}

void RenderService::frameSent(uint64_t id) {
  std::lock_guard lock(mutex_);
  const auto it = clients_.find(id);
  if (it == clients_.end()) return;
  it->second->inFlight = false;
  wake_.notify_all();
}

RenderServiceStats RenderService::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

bool RenderService::pick(Clock::time_point now, Job& job, Clock::time_point& wake) {
  wake = Clock::time_point::max();
  if (clients_.empty()) return false;
  // Clients moving at once share the interactive budget: each round of their frames together
  // should take about interactiveTargetMs.
  int active = 0;
  for (const auto& [id, c] : clients_)
    active += c->version != c->renderedVersion || now < c->restAt;
  const double budgetMs = settings_.interactiveTargetMs / std::max(active, 1);
  // Changed views first, round robin from the client served last, so moving viewers stay
  // fluid; a resting view's full-quality frame waits for them, but never longer than
  // finalMaxWaitMs (the one that has waited longest goes first).
  std::shared_ptr<Client> changedPick, restingPick;
  auto it = clients_.upper_bound(lastServed_);
  for (size_t n = 0; n < clients_.size(); ++n, ++it) {
    if (it == clients_.end()) it = clients_.begin();
    const Client& c = *it->second;
    if (c.inFlight) continue;
    const bool changed = c.version != c.renderedVersion;
    if (changed) {
      if (!changedPick) changedPick = it->second;
    } else if (!c.renderedFinal) {
      if (now < c.restAt) {
        wake = std::min(wake, c.restAt);
      } else if (!restingPick || c.restAt < restingPick->restAt) {
        restingPick = it->second;
      }
    }
  }
  const auto maxWait = std::chrono::microseconds(int64_t(settings_.finalMaxWaitMs * 1e3));
  std::shared_ptr<Client> chosen = changedPick;
  if (restingPick && (!changedPick || now - restingPick->restAt >= maxWait)) chosen = restingPick;
  if (!chosen) return false;
  {
    Client& c = *chosen;
    const bool changed = c.version != c.renderedVersion;
    const bool moving = now < c.restAt;
    job.client = chosen;
    job.state = c.state;
    job.version = c.version;
    job.inputSeq = c.inputSeq;
    job.frame = ++c.frames;
    const double cost = c.cost >= 0 ? c.cost : globalCost_;
    const float coarseStep = std::min(c.state.step * settings_.coarseStepFactor, 8.0f);
    const double fullMs = cost * costUnits(c.state.width, c.state.height, c.state.step);
    // A change while moving, or one whose full frame would be slow, gets a coarse frame first.
    job.final =
        !changed ||
        (!moving && (c.finalNext || (cost >= 0 && fullMs <= settings_.interactiveTargetMs)));
    c.finalNext = false;
    job.scale = 1;
    if (!job.final) {
      if (cost < 0) {
        job.scale = 2;
      } else {
        while (job.scale < settings_.maxCoarseScale &&
               cost * costUnits(c.state.width / job.scale, c.state.height / job.scale, coarseStep) >
                   budgetMs) {
          ++job.scale;
        }
      }
    }
    lastServed_ = c.id;
  }
  return true;
}

void RenderService::produce(Job& job) {
  Client& c = *job.client;
  const float stepFactor = job.final ? 1.0f : settings_.coarseStepFactor;
  try {
    const Volume* volume = volume_.get();
    Renderer* renderer = renderer_.get();
    if (prefetcher_) {
      // The viewer's step, and the next one prepared meanwhile (playing wraps around).
      const int64_t t = job.state.time;
      auto& slot =
          static_cast<ServiceSlot&>(prefetcher_->acquire(t, t + 1 < series_.steps ? t + 1 : 0));
      volume = slot.volume.get();
      renderer = slot.renderer.get();
    }
    const Camera camera = makeCamera(*volume, job.state);
    RenderOptions o = makeOptions(*volume, job.state, job.scale, stepFactor);
    o.threads = settings_.threads;
    o.ess = settings_.ess;
    const TransferFunction& tf = job.state.tf ? *job.state.tf : defaultTf_;
    const auto t0 = Clock::now();
    const Image image = renderer->render(camera, tf, o, nullptr);
    const auto t1 = Clock::now();
    const Rgb8 rgb = toSrgb8(image);
    const std::vector<unsigned char> bytes =
        job.final ? encodePng(rgb, settings_.pngLevel) : jpeg_.encode(rgb, settings_.jpegQuality);
    const auto t2 = Clock::now();
    using Ms = std::chrono::duration<double, std::milli>;
    FrameInfo info;
    info.frame = job.frame;
    info.inputSeq = job.inputSeq;
    info.format = job.final ? "png" : "jpeg";
    info.width = o.width;
    info.height = o.height;
    info.final = job.final;
    info.scale = job.scale;
    info.step = o.stepVoxels;
    info.time = job.state.time;
    info.renderMs = Ms(t1 - t0).count();
    info.encodeMs = Ms(t2 - t1).count();
    auto message = std::make_shared<const std::string>(packFrame(info, bytes));
    {
      std::lock_guard lock(mutex_);
      const double measured = info.renderMs / costUnits(o.width, o.height, o.stepVoxels);
      c.cost = c.cost < 0 ? measured : 0.7 * c.cost + 0.3 * measured;
      globalCost_ = c.cost;
      c.renderedVersion = job.version;
      c.renderedFinal = job.final;
      (job.final ? stats_.finalFrames : stats_.coarseFrames) += 1;
      // Under the lock, so nothing reaches a client after removeClient() returns.
      if (!c.closed) {
        c.inFlight = true;
        c.deliver(std::move(message));
      }
    }
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    c.renderedVersion = job.version;
    c.renderedFinal = true;  // no retry until the state changes again
    ++stats_.renderErrors;
    if (!c.closed) c.report(errorJson(std::string("render: ") + e.what(), job.inputSeq));
  }
}

void RenderService::loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    Job job;
    Clock::time_point wake;
    if (!pick(Clock::now(), job, wake)) {
      if (wake == Clock::time_point::max()) {
        wake_.wait(lock);
      } else {
        wake_.wait_until(lock, wake);
      }
      continue;
    }
    lock.unlock();
    produce(job);
    job.client.reset();
    lock.lock();
  }
}

}  // namespace volcast::web
