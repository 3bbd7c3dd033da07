// One render thread serves every client in turn, newest state first: a client's messages only
// replace its state (latest wins, nothing queues), and a client gets its next frame only after
// the previous one has left its socket, so a slow or vanished client costs no memory.
//
// Progressive refinement: while a client's input is interactive (and for refineDelay after),
// frames are coarse (image size / scale, step x coarseStepFactor, JPEG), the scale chosen from
// the measured cost so a frame fits interactiveTargetMs; when the view rests, one full-quality
// lossless PNG follows. Clients moving at the same time share that budget, and their coarse
// frames go before resting clients' final ones (which wait at most finalMaxWaitMs).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "server/image_encode.h"
#include "server/protocol.h"
#include "server/view_state.h"
#include "volcast/renderer.h"
#include "volcast/series_prefetcher.h"

namespace volcast::web {

struct RenderSettings {
  double interactiveTargetMs = 40;  // budget of a coarse frame's render
  int maxCoarseScale = 8;
  float coarseStepFactor = 2.0f;
  double refineDelayMs = 150;   // quiet time after interactive input before the final frame
  double finalMaxWaitMs = 500;  // longest a resting view's final frame yields to moving ones
  int jpegQuality = 85;
  int pngLevel = 1;
  int threads = 0;              // CPU backend threads (0 = all)
  EssMode ess = EssMode::None;  // empty-space skipping, where the backend has it
};

// A time series the viewers step through: step t's volume (read on any thread) and a factory of
// the second renderer, which prepares a viewer's next step (read + octree) while the first
// renders (volcast/series_prefetcher.h).
struct TimeSeries {
  int64_t steps = 1;
  std::function<std::shared_ptr<const Volume>(int64_t)> load;
  std::function<std::unique_ptr<Renderer>()> makeRenderer;
};

struct RenderServiceStats {
  uint64_t coarseFrames = 0, finalFrames = 0, renderErrors = 0;
  size_t clients = 0;
};

class RenderService {
 public:
  using Clock = std::chrono::steady_clock;
  // Called on the render thread, with the service's lock held, with a finished binary frame
  // message: it must only hand the frame over (post it), never block or call the service.
  // Nothing is delivered to a client after removeClient() has returned.
  using Deliver = std::function<void(std::shared_ptr<const std::string> frame)>;
  // The same for an error message (JSON text) for the client.
  using Report = std::function<void(std::string errorMessage)>;

  // volume: the one served, or a series' step 0 (the hello describes it).
  RenderService(std::shared_ptr<const Volume> volume, std::unique_ptr<Renderer> renderer,
                RenderSettings settings, TimeSeries series = {});
  ~RenderService();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  uint64_t addClient(ViewState initial, Deliver deliver, Report report);
  void removeClient(uint64_t id);
  // Forgets every client (and the callbacks it holds) at shutdown.
  void removeAllClients();
  // Applies a parsed message (throws Error and changes nothing when the result is refused).
  void update(uint64_t id, const ClientMessage& message);
  // The client's last frame has been written out; it may be given the next one.
  void frameSent(uint64_t id);

  RenderServiceStats stats() const;
  const Volume& volume() const { return *volume_; }
  std::string backendName() const { return backend_; }
  std::string deviceName() const { return device_; }
  void stop();

 private:
  struct Client;
  struct Job;
  bool pick(Clock::time_point now, Job& job, Clock::time_point& wake);
  void produce(Job& job);
  void loop();

  std::shared_ptr<const Volume> volume_;
  std::unique_ptr<Renderer> renderer_;  // one volume (a series: the prefetcher's slots render)
  TimeSeries series_;
  std::unique_ptr<SeriesPrefetcher> prefetcher_;  // render thread only
  RenderSettings settings_;
  TransferFunction defaultTf_;
  std::string backend_, device_;
  JpegEncoder jpeg_;  // render thread only

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<uint64_t, std::shared_ptr<Client>> clients_;
  uint64_t nextId_ = 1, lastServed_ = 0;
  double globalCost_ = -1;  // ms per million (pixels / step), the newest measurement
  RenderServiceStats stats_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace volcast::web
