// The render service with the real CPU renderer: frames match a direct render, latest state
// wins, one frame in flight per client, progressive refinement, removal is final.
#include <gtest/gtest.h>

#include <condition_variable>
#include <nlohmann/json.hpp>

#include "server/image_encode.h"
#include "server/render_service.h"
#include "test_support.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast_testing/procedural.h"

namespace volcast::web {
namespace {

using namespace std::chrono_literals;

struct Received {
  nlohmann::json header;
  std::string image;
};

// Collects what the service hands a client; acknowledges frames only when told to.
class Sink {
 public:
  RenderService::Deliver deliver() {
    return [this](std::shared_ptr<const std::string> m) {
      const UnpackedFrame u = unpackFrame(*m);
      std::lock_guard lock(mutex_);
      frames_.push_back({nlohmann::json::parse(u.header), std::string(u.image)});
      cv_.notify_all();
    };
  }
  RenderService::Report report() {
    return [this](std::string e) {
      std::lock_guard lock(mutex_);
      errors_.push_back(std::move(e));
      cv_.notify_all();
    };
  }
  // Waits until a frame satisfying pred has arrived; returns it.
  template <class Pred>
  std::optional<Received> waitFor(Pred pred, std::chrono::milliseconds timeout = 20s) {
    std::unique_lock lock(mutex_);
    std::optional<Received> found;
    cv_.wait_for(lock, timeout, [&] {
      for (const Received& r : frames_) {
        if (pred(r)) {
          found = r;
          return true;
        }
      }
      return false;
    });
    return found;
  }
  size_t count() {
    std::lock_guard lock(mutex_);
    return frames_.size();
  }
  std::vector<Received> frames() {
    std::lock_guard lock(mutex_);
    return frames_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Received> frames_;
  std::vector<std::string> errors_;
};

std::shared_ptr<Volume> phantom() {
  return std::make_shared<Volume>(testing::sheppLogan(24));
}

ViewState smallView(float azimuth) {
  ViewState s;
  s.width = 40;
  s.height = 32;
  s.azimuth = azimuth;
  s.tf = std::make_shared<const TransferFunction>(TransferFunction::preset("ct-soft-bone"));
  return s;
}

ClientMessage move(uint64_t seq, float azimuth, bool interactive) {
  ClientMessage m;
  m.seq = seq;
  m.interactive = interactive;
  m.update.azimuth = azimuth;
  return m;
}

// Decodes a PNG frame through the project's own reader.
Rgb8 decodePng(const std::string& bytes) {
  const std::string path = testing::testOutputPath("web_service_frame.png");
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  return toSrgb8(readPng(path));
}

TEST(WebRenderService, FinalFramesEqualADirectRenderForEachClientsOwnCamera) {
  auto volume = phantom();
  RenderService service(volume, Renderer::create(Backend::Cpu), {});
  Sink a, b;
  const uint64_t ia = service.addClient(smallView(10), a.deliver(), a.report());
  const uint64_t ib = service.addClient(smallView(100), b.deliver(), b.report());
  auto isFinal = [](const Received& r) { return r.header["final"].get<bool>(); };
  // Unacknowledged clients get exactly one frame each; acknowledge until the final ones arrive.
  for (int round = 0; round < 10; ++round) {
    if (a.waitFor(isFinal, 10ms) && b.waitFor(isFinal, 10ms)) break;
    a.waitFor([](const Received&) { return true; });
    b.waitFor([](const Received&) { return true; });
    service.frameSent(ia);
    service.frameSent(ib);
  }
  const auto fa = a.waitFor(isFinal), fb = b.waitFor(isFinal);
  ASSERT_TRUE(fa && fb);
  EXPECT_EQ(fa->header["format"], "png");
  EXPECT_EQ(fa->header["width"], 40);
  EXPECT_EQ(fa->header["height"], 32);
  auto direct = Renderer::create(Backend::Cpu);
  direct->setVolume(volume);
  for (auto [frame, azimuth] : {std::pair{*fa, 10.0f}, std::pair{*fb, 100.0f}}) {
    const ViewState s = smallView(azimuth);
    const Rgb8 expected =
        toSrgb8(direct->render(makeCamera(*volume, s), *s.tf, makeOptions(*volume, s), nullptr));
    EXPECT_EQ(decodePng(frame.image).pixels, expected.pixels) << "azimuth " << azimuth;
  }
  EXPECT_NE(fa->image, fb->image) << "two cameras, one image";
}

TEST(WebRenderService, ConservativeSkippingGivesTheSameFinalFrame) {
  auto volume = std::make_shared<Volume>(testing::sparseBlobs(32, 6, 11));
  std::vector<std::string> images;
  for (EssMode ess : {EssMode::None, EssMode::Conservative}) {
    RenderSettings settings;
    settings.ess = ess;
    RenderService service(volume, Renderer::create(Backend::Cpu), settings);
    Sink sink;
    ViewState view = smallView(25);
    view.clipMin = {0.1f, 0, 0};  // the clip box narrows the skipping too
    const uint64_t id = service.addClient(view, sink.deliver(), sink.report());
    auto isFinal = [](const Received& r) { return r.header["final"].get<bool>(); };
    while (!sink.waitFor(isFinal, 20ms)) {
      ASSERT_TRUE(sink.waitFor([](const Received&) { return true; }));
      service.frameSent(id);
    }
    images.push_back(sink.waitFor(isFinal)->image);
  }
  ASSERT_EQ(images.size(), 2u);
  const Rgb8 none = decodePng(images[0]), skipped = decodePng(images[1]);
  EXPECT_TRUE(std::any_of(none.pixels.begin(), none.pixels.end(), [](auto v) { return v > 20; }))
      << "nothing visible: the comparison would prove nothing";
  EXPECT_EQ(none.pixels, skipped.pixels);
}

TEST(WebRenderService, OneFrameInFlightAndTheNewestStateWins) {
  RenderService service(phantom(), Renderer::create(Backend::Cpu), {});
  Sink sink;
  const uint64_t id = service.addClient(smallView(0), sink.deliver(), sink.report());
  ASSERT_TRUE(sink.waitFor([](const Received&) { return true; }));
  // The first frame is not acknowledged: a flood of inputs must not produce frames or queue.
  for (uint64_t seq = 1; seq <= 200; ++seq)
    service.update(id, move(seq, float(seq), true));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(sink.count(), 1u) << "a frame was sent while the previous one was in flight";
  service.frameSent(id);
  const auto next = sink.waitFor([](const Received& r) { return r.header["inputSeq"] == 200; });
  ASSERT_TRUE(next) << "the newest input never showed";
  EXPECT_EQ(sink.count(), 2u) << "stale states were rendered";
}

TEST(WebRenderService, CoarseWhileMovingThenOneLosslessFrameAtRest) {
  RenderSettings settings;
  settings.refineDelayMs = 100;
  settings.interactiveTargetMs = 0.001;  // force the coarsest scale
  settings.maxCoarseScale = 4;
  RenderService service(phantom(), Renderer::create(Backend::Cpu), settings);
  Sink sink;
  const uint64_t id = service.addClient(smallView(0), sink.deliver(), sink.report());
  // Acknowledge every frame as it comes, like a fast client.
  std::atomic<bool> done{false};
  std::thread ack([&] {
    size_t seen = 0;
    while (!done) {
      if (sink.count() > seen) {
        seen = sink.count();
        service.frameSent(id);
      }
      std::this_thread::sleep_for(1ms);
    }
  });
  ASSERT_TRUE(sink.waitFor([](const Received& r) { return r.header["final"].get<bool>(); }));
  const size_t before = sink.count();
  service.update(id, move(1, 45, true));
  const auto coarse = sink.waitFor([](const Received& r) { return r.header["inputSeq"] == 1; });
  ASSERT_TRUE(coarse);
  EXPECT_EQ(coarse->header["format"], "jpeg");
  EXPECT_FALSE(coarse->header["final"].get<bool>());
  EXPECT_EQ(coarse->header["scale"], 4);
  EXPECT_EQ(coarse->header["width"], 10);
  EXPECT_EQ(coarse->header["step"], 1.0f);
  // No more input: after the refine delay the full-quality frame follows by itself.
  const auto t0 = std::chrono::steady_clock::now();
  const auto fin = sink.waitFor(
      [](const Received& r) { return r.header["inputSeq"] == 1 && r.header["final"].get<bool>(); });
  ASSERT_TRUE(fin);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 50ms);
  EXPECT_EQ(fin->header["format"], "png");
  EXPECT_EQ(fin->header["width"], 40);
  EXPECT_EQ(fin->header["step"], 0.5f);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(sink.count(), before + 2) << "frames kept coming for a resting view";
  done = true;
  ack.join();
}

TEST(WebRenderService, EveryMessageIsAnsweredAndAnEmptyOneAtRestGetsTheFinalFrameAtOnce) {
  RenderSettings settings;
  settings.interactiveTargetMs = 0.001;  // any change would get a coarse frame first
  RenderService service(phantom(), Renderer::create(Backend::Cpu), settings);
  Sink sink;
  const uint64_t id = service.addClient(smallView(0), sink.deliver(), sink.report());
  auto isFinal = [](const Received& r) { return r.header["final"].get<bool>(); };
  while (!sink.waitFor(isFinal, 20ms)) {
    ASSERT_TRUE(sink.waitFor([](const Received&) { return true; }));
    service.frameSent(id);
  }
  service.frameSent(id);
  const size_t before = sink.count();
  ClientMessage nothing;  // the end of a gesture: no fields, not interactive
  nothing.seq = 5;
  service.update(id, nothing);
  const auto f = sink.waitFor([](const Received& r) { return r.header["inputSeq"] == 5; });
  ASSERT_TRUE(f) << "a message that changed nothing was never answered";
  EXPECT_TRUE(f->header["final"].get<bool>());
  EXPECT_EQ(sink.count(), before + 1) << "a coarse frame came first";
}

TEST(WebRenderService, NothingReachesARemovedClientAndRefusedUpdatesThrow) {
  RenderService service(phantom(), Renderer::create(Backend::Cpu), {});
  for (int i = 0; i < 20; ++i) {
    auto sink = std::make_shared<Sink>();
    auto removed = std::make_shared<std::atomic<bool>>(false);
    auto deliver = sink->deliver();
    const uint64_t id = service.addClient(
        smallView(float(i)),
        [removed, deliver](std::shared_ptr<const std::string> m) {
          ASSERT_FALSE(*removed) << "a frame was delivered after removeClient returned";
          deliver(std::move(m));
        },
        sink->report());
    if (i % 2) std::this_thread::sleep_for(std::chrono::milliseconds(i));  // mid-frame, often
    service.removeClient(id);
    *removed = true;
    service.update(id, move(1, 5, false));  // unknown now: ignored
    service.frameSent(id);
  }
  EXPECT_EQ(service.stats().clients, 0u);
  Sink sink;
  const uint64_t id = service.addClient(smallView(0), sink.deliver(), sink.report());
  ClientMessage bad;
  bad.update.clipMin = std::array<float, 3>{1, 1, 1};
  EXPECT_THROW(service.update(id, bad), Error);
  EXPECT_TRUE(sink.waitFor([](const Received&) { return true; })) << "the service stopped serving";
}

}  // namespace
}  // namespace volcast::web

namespace volcast::web {
namespace {

// A series served: each client's time picks its step (read and prepared by the prefetch
// thread), and the final frame of step t is the direct render of that step.
TEST(WebRenderService, ASeriesServesEachClientsStep) {
  std::vector<std::shared_ptr<Volume>> steps;
  for (uint32_t t = 0; t < 3; ++t)
    steps.push_back(std::make_shared<Volume>(testing::sparseBlobs(24, 3, 7 + t)));
  TimeSeries series;
  series.steps = 3;
  series.load = [&steps](int64_t t) { return std::shared_ptr<const Volume>(steps[size_t(t)]); };
  series.makeRenderer = [] { return Renderer::create(Backend::Cpu); };
  RenderService service(steps[0], Renderer::create(Backend::Cpu), {}, series);
  Sink sink;
  ViewState view = smallView(40);
  view.tf = std::make_shared<const TransferFunction>(TransferFunction::preset("cool-warm"));
  const uint64_t id = service.addClient(view, sink.deliver(), sink.report());
  auto finalAt = [](int64_t t) {
    return
        [t](const Received& r) { return r.header["final"].get<bool>() && r.header["time"] == t; };
  };
  auto direct = Renderer::create(Backend::Cpu);
  for (int64_t t : {0, 2, 1}) {
    ClientMessage m;
    m.seq = uint64_t(t + 1);
    m.update.time = t;
    if (t != 0) service.update(id, m);
    while (!sink.waitFor(finalAt(t), 20ms)) {
      ASSERT_TRUE(sink.waitFor([](const Received&) { return true; }));
      service.frameSent(id);
    }
    service.frameSent(id);
    const Volume& v = *steps[size_t(t)];
    direct->setVolume(steps[size_t(t)]);
    view.time = t;
    const Rgb8 expected =
        toSrgb8(direct->render(makeCamera(v, view), *view.tf, makeOptions(v, view), nullptr));
    EXPECT_EQ(decodePng(sink.waitFor(finalAt(t))->image).pixels, expected.pixels) << "step " << t;
  }
}

}  // namespace
}  // namespace volcast::web
