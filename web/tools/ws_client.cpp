// volcast_ws_client: a scripted viewer for `volcast serve`, without a browser. Each of N clients
// (one thread each) connects, asks for its image size, then turns the camera F times, one
// interactive input at a time, timing input -> frame received (and JPEG decoded); every K-th
// input is a resting one that waits for the full-quality PNG. Prints a table, writes JSON, and
// exits non-zero when any client saw an error, a timeout or a dropped connection.
//
//   volcast_ws_client --port 8080 --clients 20 --frames 200 --size 64x64 --json out.json
#include <turbojpeg.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

namespace {

struct Args {
  std::string host = "127.0.0.1";
  std::string port = "8080";
  int clients = 1, frames = 200, finalEvery = 0, width = 64, height = 64;
  double timeoutS = 30;
  int pauseMs = 0;  // between a frame and the next input: a user's pace (0: as fast as possible)
  std::string jsonPath;
  bool decode = true;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "volcast_ws_client: %s\nusage: volcast_ws_client [--host H] [--port P] "
               "[--clients N] [--frames F] [--final-every K] [--size WxH] [--timeout-s S] "
               "[--pause-ms MS] [--no-decode] [--json PATH]\n",
               why.c_str());
  std::exit(1);
}

int toInt(const std::string& flag, const std::string& v, int lo, int hi) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (!end || *end || x < lo || x > hi) {
    usage(flag + ": expected a whole number " + std::to_string(lo) + ".." + std::to_string(hi) +
          ", found '" + v + "'");
  }
  return int(x);
}

Args parseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(f + ": needs a value");
      return argv[++i];
    };
    if (f == "--host") {
      a.host = value();
    } else if (f == "--port") {
      a.port = value();
    } else if (f == "--clients") {
      a.clients = toInt(f, value(), 1, 1000);
    } else if (f == "--frames") {
      a.frames = toInt(f, value(), 1, 10000000);
    } else if (f == "--final-every") {
      a.finalEvery = toInt(f, value(), 0, 10000000);
    } else if (f == "--size") {
      const std::string s = value();
      const auto x = s.find('x');
      if (x == std::string::npos) usage("--size: expected WxH, found '" + s + "'");
      a.width = toInt(f, s.substr(0, x), 1, 16384);
      a.height = toInt(f, s.substr(x + 1), 1, 16384);
    } else if (f == "--timeout-s") {
      a.timeoutS = toInt(f, value(), 1, 3600);
    } else if (f == "--pause-ms") {
      a.pauseMs = toInt(f, value(), 0, 60000);
    } else if (f == "--no-decode") {
      a.decode = false;
    } else if (f == "--json") {
      a.jsonPath = value();
    } else {
      usage("unknown option '" + f + "'");
    }
  }
  return a;
}

struct ClientResult {
  std::vector<double> coarseMs, finalMs, renderMs;  // input -> frame, per kind; server render
  uint64_t frames = 0, staleFrames = 0, bytes = 0;
  std::string error;
};

struct Frame {
  json header;
  std::string image;
};

class Viewer {
 public:
  Viewer(const Args& a) : args_(a), ws_(ioc_) {}

  void connect() {
    tcp::resolver resolver(ioc_);
    net::connect(beast::get_lowest_layer(ws_), resolver.resolve(args_.host, args_.port));
    ws_.read_message_max(64 * 1024 * 1024);
    ws_.handshake(args_.host + ":" + args_.port, "/ws");
    const std::string hello = readText();
    const json h = json::parse(hello);
    if (h.value("type", "") != "hello") throw std::runtime_error("first message is not hello");
    backend_ = h.value("backend", "?");
    device_ = h.value("device", "?");
  }

  // Sends an update and waits for a frame that reflects it (a final one when asked).
  Frame exchange(const json& update, bool wantFinal, ClientResult& r) {
    const uint64_t seq = update.at("seq").get<uint64_t>();
    ws_.text(true);
    ws_.write(net::buffer(update.dump()));
    for (;;) {
      Frame f = readFrame();
      ++r.frames;
      r.bytes += f.image.size();
      const bool current = f.header.at("inputSeq").get<uint64_t>() >= seq;
      if (current && (!wantFinal || f.header.at("final").get<bool>())) return f;
      ++r.staleFrames;
    }
  }

  void decodeJpeg(const std::string& bytes) {
    if (!decoder_) decoder_ = tjInitDecompress();
    int w = 0, h = 0, sub = 0, colour = 0;
    auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    if (tjDecompressHeader3(decoder_, data, (unsigned long)bytes.size(), &w, &h, &sub, &colour)) {
      throw std::runtime_error(std::string("JPEG header: ") + tjGetErrorStr2(decoder_));
    }
    pixels_.resize(size_t(w) * size_t(h) * 3);
    if (tjDecompress2(decoder_, data, (unsigned long)bytes.size(), pixels_.data(), w, 0, h,
                      TJPF_RGB, TJFLAG_FASTDCT)) {
      throw std::runtime_error(std::string("JPEG: ") + tjGetErrorStr2(decoder_));
    }
  }

  void close() {
    beast::error_code ec;
    ws_.close(websocket::close_code::normal, ec);
  }

  ~Viewer() {
    if (decoder_) tjDestroy(decoder_);
  }

  std::string backend_, device_;

 private:
  std::string readOne(bool& text) {
    beast::flat_buffer buffer;
    ws_.read(buffer);
    text = ws_.got_text();
    return beast::buffers_to_string(buffer.data());
  }

  std::string readText() {
    bool text = false;
    std::string m = readOne(text);
    if (!text) throw std::runtime_error("expected a text message");
    return m;
  }

  Frame readFrame() {
    for (;;) {
      bool text = false;
      std::string m = readOne(text);
      if (text) {
        const json j = json::parse(m);
        if (j.value("type", "") == "error") {
          throw std::runtime_error("server error: " + j.value("message", m));
        }
        continue;
      }
      if (m.size() < 4) throw std::runtime_error("frame shorter than 4 bytes");
      uint32_t n = 0;
      for (int i = 0; i < 4; ++i)
        n |= uint32_t(uint8_t(m[size_t(i)])) << (8 * i);
      if (n > m.size() - 4) throw std::runtime_error("frame header length out of range");
      Frame f{json::parse(m.substr(4, n)), m.substr(4 + n)};
      if (f.image.size() != f.header.at("bytes").get<size_t>()) {
        throw std::runtime_error("frame image size differs from its header");
      }
      return f;
    }
  }

  const Args& args_;
  net::io_context ioc_;
  websocket::stream<tcp::socket> ws_;
  tjhandle decoder_ = nullptr;
  std::vector<unsigned char> pixels_;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double idx = p * double(v.size() - 1);
  const size_t i = size_t(idx);
  const double f = idx - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

json summary(const std::vector<double>& v) {
  return {{"count", v.size()},
          {"median", percentile(v, 0.5)},
          {"p90", percentile(v, 0.9)},
          {"p99", percentile(v, 0.99)},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}

void runClient(const Args& a, int index, ClientResult& r, std::string& backend, std::mutex& m) {
  try {
    Viewer v(a);
    v.connect();
    {
      std::lock_guard lock(m);
      backend = v.backend_ + " (" + v.device_ + ")";
    }
    uint64_t seq = 1;
    const double az0 = 30.0 + 17.0 * index;
    v.exchange({{"type", "update"},
                {"seq", seq},
                {"size", {a.width, a.height}},
                {"camera", {{"azimuth", az0}}}},
               true, r);
    for (int i = 1; i <= a.frames; ++i) {
      if (a.pauseMs > 0) std::this_thread::sleep_for(std::chrono::milliseconds(a.pauseMs));
      const bool rest = a.finalEvery > 0 && i % a.finalEvery == 0;
      const json update = {{"type", "update"},
                           {"seq", ++seq},
                           {"interactive", !rest},
                           {"camera", {{"azimuth", az0 + 3.0 * i}, {"elevation", 20.0}}}};
      const auto t0 = Clock::now();
      const Frame f = v.exchange(update, rest, r);
      if (a.decode && f.header.at("format") == "jpeg") v.decodeJpeg(f.image);
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      (rest ? r.finalMs : r.coarseMs).push_back(ms);
      r.renderMs.push_back(f.header.at("renderMs").get<double>());
    }
    v.close();
  } catch (const std::exception& e) {
    r.error = e.what();
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parseArgs(argc, argv);
  std::vector<ClientResult> results(size_t(a.clients));
  std::string backend = "?";
  std::mutex m;
  const auto t0 = Clock::now();
  {
    std::vector<std::thread> threads;
    for (int i = 0; i < a.clients; ++i) {
      threads.emplace_back([&, i] { runClient(a, i, results[size_t(i)], backend, m); });
    }
    for (auto& t : threads)
      t.join();
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<double> coarse, fin, render;
  uint64_t frames = 0, stale = 0, bytes = 0;
  int failed = 0;
  json errors = json::array();
  for (size_t i = 0; i < results.size(); ++i) {
    const ClientResult& r = results[i];
    coarse.insert(coarse.end(), r.coarseMs.begin(), r.coarseMs.end());
    fin.insert(fin.end(), r.finalMs.begin(), r.finalMs.end());
    render.insert(render.end(), r.renderMs.begin(), r.renderMs.end());
    frames += r.frames;
    stale += r.staleFrames;
    bytes += r.bytes;
    if (!r.error.empty()) {
      ++failed;
      errors.push_back("client " + std::to_string(i) + ": " + r.error);
    }
  }
  const json out = {{"backend", backend},
                    {"clients", a.clients},
                    {"framesPerClient", a.frames},
                    {"size", {a.width, a.height}},
                    {"finalEvery", a.finalEvery},
                    {"seconds", seconds},
                    {"framesReceived", frames},
                    {"staleFrames", stale},
                    {"bytesReceived", bytes},
                    {"framesPerSecond", double(frames) / seconds},
                    {"inputToCoarseFrameMs", summary(coarse)},
                    {"inputToFinalFrameMs", summary(fin)},
                    {"serverRenderMs", summary(render)},
                    {"failedClients", failed},
                    {"errors", errors}};
  std::printf("backend %s; %d clients x %d inputs at %dx%d in %.2f s (%llu frames, %.1f/s)\n",
              backend.c_str(), a.clients, a.frames, a.width, a.height, seconds,
              (unsigned long long)frames, double(frames) / seconds);
  std::printf("%-26s %8s %8s %8s %8s %8s\n", "ms", "count", "median", "p90", "p99", "max");
  for (const auto& [name, key] : {std::pair{"input -> coarse frame", "inputToCoarseFrameMs"},
                                  std::pair{"input -> final frame", "inputToFinalFrameMs"},
                                  std::pair{"server render", "serverRenderMs"}}) {
    const json& s = out[key];
    std::printf("%-26s %8zu %8.2f %8.2f %8.2f %8.2f\n", name, s["count"].get<size_t>(),
                s["median"].get<double>(), s["p90"].get<double>(), s["p99"].get<double>(),
                s["max"].get<double>());
  }
  for (const auto& e : errors)
    std::printf("error: %s\n", e.get<std::string>().c_str());
  if (!a.jsonPath.empty()) std::ofstream(a.jsonPath) << out.dump(2) << "\n";
  return failed ? 3 : 0;
}
