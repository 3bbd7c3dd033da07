// volcast bench: the seed's experiments (chapter 6.5) on this machine, through the public API.
//   datasets  stage 1 vs stage 2 per dataset (Fig. 6.6) and every skipping variant vs none
//   volume    fps vs volume size 64^3 .. 1024^3 (Fig. 6.7)
//   screen    fps vs screen size 256^2 .. 4096^2 (Fig. 6.8)
//   cpu       GPU vs the CPU backend on all cores (Fig. 6.9)
//   balance   stage-1 rays/s for 1..16 threads vs the GPU's consumption
//   units     unit size and stream count of the pipeline; k
// Writes OUT/bench.json (every number and one per-unit timeline per dataset) and OUT/bench.md;
// bench/plot_bench.py draws the figures from the JSON.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "arg_parsing.h"
#include "bench_measure.h"
#include "commands.h"
#include "volcast/error.h"
#include "volcast/input_file.h"
#include "volcast/io.h"
#include "volcast/output_file.h"
#include "volcast/phantom.h"
#include "volcast/renderer.h"
#include "volume_source.h"

namespace volcast::cli {

namespace {

struct BenchArgs {
  std::string out = "bench-out";
  std::string datasets;  // manifest: name path X Y Z type header sx sy sz [tf]
  std::string experiments = "datasets,volume,screen,cpu,balance,units";
  int frames = 12, cpuFrames = 3, warmup = 2;
  int image = 1024;
  int maxVolume = 1024, maxScreen = 4096;
  double timeLimit = 300;
  bool noProcedural = false, quiet = false;
  std::string command;
};

struct Dataset {
  std::string name;
  std::shared_ptr<Volume> volume;
  std::string tf;
};

using Clock = std::chrono::steady_clock;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::vector<Dataset> loadManifest(const std::string& path) {
  std::vector<Dataset> out;
  std::istringstream in(readInputFile(path, uint64_t(1) << 20, "manifest"));
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name, file, type, tf;
    long long x = 0, y = 0, z = 0;
    uint64_t header = 0;
    float sx = 1, sy = 1, sz = 1;
    if (!(ls >> name >> file >> x >> y >> z >> type >> header >> sx >> sy >> sz)) {
      throwBadInput(path, "line " + std::to_string(lineNo),
                    "name path X Y Z type headerBytes sx sy sz [tf]", line);
    }
    ls >> tf;
    const auto t = parseVoxelType(type);
    if (!t) throwBadInput(path, "line " + std::to_string(lineNo) + " type", "u8|u16|i16|f32", type);
    if (!std::filesystem::path(file).is_absolute()) {
      file = (std::filesystem::path(path).parent_path() / file).string();
    }
    if (!std::filesystem::exists(file)) {
      std::fprintf(stderr, "bench: %s: %s is missing; skipped\n", name.c_str(), file.c_str());
      continue;
    }
    RawParams raw;
    raw.dims = {x, y, z};
    raw.type = *t;
    raw.spacing = {sx, sy, sz};
    raw.headerBytes = header;
    LoadOptions lo;
    lo.format = "raw";
    lo.raw = raw;
    lo.progress = false;
    Dataset d;
    d.name = name;
    d.volume = std::make_shared<Volume>(loadVolume(file, lo));
    d.volume->source = name;
    d.tf = tf.empty() ? "ct-soft-bone" : tf;
    out.push_back(std::move(d));
  }
  return out;
}

std::shared_ptr<Volume> phantomOfSize(int n) {
  if (n <= 512) return std::make_shared<Volume>(sheppLogan(n));
  return std::make_shared<Volume>(upsample2x(sheppLogan(n / 2)));
}

RenderOptions baseOptions(int w, int h) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  o.streaming.reuseWorklists = false;  // every timed frame runs stage 1 (a moving camera)
  return o;
}

// The variants of a GPU measurement: ess mode, where stage 1 runs, schedule.
RenderOptions variantOptions(RenderOptions o, const std::string& v) {
  if (v == "none") {
    o.ess = EssMode::None;
    return o;
  }
  const auto parts = split(v, '/');
  o.ess = parts[0] == "corners" ? EssMode::Corners : EssMode::Conservative;
  const std::string site = parts.size() > 1 ? parts[1] : "auto";
  if (site == "cpu" || site == "cpu-serial") o.streaming.essOn = EssPlacement::Cpu;
  if (site == "gpu") o.streaming.essOn = EssPlacement::Gpu;
  if (site == "cpu-serial") o.streaming.schedule = StreamSchedule::Serial;
  if (site == "reuse") o.streaming.reuseWorklists = true;
  return o;
}

std::string fmt(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

class Report {
 public:
  void section(const std::string& title, const std::vector<std::string>& header) {
    md_ += "\n## " + title + "\n\n|";
    for (const auto& h : header)
      md_ += " " + h + " |";
    md_ += "\n|";
    for (size_t i = 0; i < header.size(); ++i)
      md_ += "---|";
    md_ += "\n";
    std::printf("\n== %s ==\n", title.c_str());
  }
  void row(const std::vector<std::string>& cells) {
    md_ += "|";
    std::string line;
    for (const auto& c : cells) {
      md_ += " " + c + " |";
      line += c + "  ";
    }
    md_ += "\n";
    std::printf("  %s\n", line.c_str());
    std::fflush(stdout);
  }
  void note(const std::string& text) { md_ += "\n" + text + "\n"; }
  const std::string& markdown() const { return md_; }

 private:
  std::string md_;
};

struct Bench {
  BenchArgs a;
  std::unique_ptr<Renderer> gpu, cpu;
  std::string gpuError;
  Report report;
  Json results = Json::object();
  Json timelines = Json::object();
  Json skippedList = Json::array();
  Clock::time_point start = Clock::now();
  Camera cameraFor(const Volume& v) const { return Camera::orbit(v, 30, 20); }

  bool overTime(const std::string& what) {
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    if (s <= a.timeLimit) return false;
    std::fprintf(stderr, "bench: time limit %.0f s reached; skipping %s\n", a.timeLimit,
                 what.c_str());
    skippedList.push(Json::raw("\"" + what + "\""));
    return true;
  }

  BenchResult runGpu(const Dataset& d, const std::string& variant, RenderOptions o,
                     Image* img = nullptr, RenderStats* st = nullptr) {
    BenchCase c{d.name,
                variant,
                d.volume,
                TransferFunction::fromSpec(d.tf),
                cameraFor(*d.volume),
                variantOptions(o, variant)};
    c.progress = !a.quiet;
    if (!gpu) {
      BenchResult r;
      r.dataset = d.name;
      r.variant = variant;
      r.error = gpuError;
      return r;
    }
    return measureCase(*gpu, c, a.warmup, a.frames, img, st);
  }

  void datasets(const std::vector<Dataset>& sets) {
    Json arr = Json::array();
    report.section("Stage 1 vs stage 2 per dataset, and every skipping variant (" +
                       std::to_string(a.image) + "^2)",
                   {"dataset", "variant", "frame ms", "stage 1 ms (summed)", "stage 2 ms",
                    "GPU wait ms", "overlap", "skipped", "samples", "max diff vs none"});
    const std::vector<std::string> variants{"none",
                                            "corners/cpu",
                                            "corners/gpu",
                                            "conservative/cpu",
                                            "conservative/cpu-serial",
                                            "conservative/gpu",
                                            "conservative/reuse"};
    for (const Dataset& d : sets) {
      if (overTime("datasets/" + d.name)) break;
      if (gpu) gpu->setVolume(d.volume);
      Image none;
      for (const std::string& v : variants) {
        Image img;
        RenderStats st;
        BenchResult r = runGpu(d, v, baseOptions(a.image, a.image), &img, &st);
        Json j = toJson(r);
        std::string diff = "-";
        if (r.ok()) {
          if (v == "none") {
            none = img;
          } else if (none.floatCount()) {
            const ImageDelta dl = compareImages(img, none);
            j.add("maxDiffVsNone", dl.maxAbs).add("psnrVsNone", dl.psnr);
            diff = fmt(dl.maxAbs, 6) + " (" + fmt(dl.psnr, 1) + " dB)";
          }
          if (v == "conservative/cpu")
            timelines.add(d.name, Json::raw(st.streaming.timelineJson()));
        }
        arr.push(j);
        report.row({d.name, v, r.ok() ? fmt(r.frameMs) : "error: " + r.error,
                    fmt(r.stage1Ms) + " (" + fmt(r.stage1CpuMs) + ")", fmt(r.stage2Ms, 3),
                    fmt(r.gpuWaitMs, 3), fmt(r.overlap, 2), fmt(100 * r.skipped, 1) + "%",
                    std::to_string(r.samples), diff});
      }
    }
    results.add("datasets", arr);
  }

  void sweep(const std::string& key, const std::string& title, const std::vector<int>& sizes,
             bool volumeSweep, const Dataset* screenSet) {
    Json arr = Json::array();
    report.section(title, {volumeSweep ? "volume" : "screen", "variant", "fps", "frame ms",
                           "stage 1 ms", "stage 2 ms", "GPU wait ms", "samples"});
    for (int n : sizes) {
      if (overTime(key + "/" + std::to_string(n))) break;
      Dataset d;
      int side = a.image;
      try {
        if (volumeSweep) {
          d.name = "phantom" + std::to_string(n);
          d.volume = phantomOfSize(n);
          d.tf = "phantom";
        } else {
          d = *screenSet;
          side = n;
        }
        if (gpu) gpu->setVolume(d.volume);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench: %s %d: %s\n", key.c_str(), n, e.what());
        continue;
      }
      for (const std::string v : {"none", "conservative/cpu", "conservative/gpu"}) {
        BenchResult r = runGpu(d, v, baseOptions(side, side));
        Json j = toJson(r);
        j.add("size", n);
        arr.push(j);
        report.row({std::to_string(n), v, fmt(r.fps(), 1),
                    r.ok() ? fmt(r.frameMs) : "error: " + r.error, fmt(r.stage1Ms),
                    fmt(r.stage2Ms, 3), fmt(r.gpuWaitMs, 3), std::to_string(r.samples)});
      }
    }
    results.add(key, arr);
  }

  void cpuVsGpu(const std::vector<Dataset>& sets) {
    Json arr = Json::array();
    const int side = std::min(512, a.image);
    report.section("GPU vs the CPU backend (" + std::to_string(side) + "^2, all cores)",
                   {"dataset", "CPU none ms", "CPU conservative ms", "GPU none ms", "GPU best ms",
                    "GPU best variant", "speed-up (best vs best)"});
    for (const Dataset& d : sets) {
      if (overTime("cpu/" + d.name)) break;
      BenchCase c{d.name,
                  "",
                  d.volume,
                  TransferFunction::fromSpec(d.tf),
                  cameraFor(*d.volume),
                  baseOptions(side, side)};
      c.progress = !a.quiet;
      cpu->setVolume(d.volume);
      c.variant = "cpu/none";
      const BenchResult cn = measureCase(*cpu, c, 1, a.cpuFrames);
      c.variant = "cpu/conservative";
      c.options.ess = EssMode::Conservative;
      const BenchResult cc = measureCase(*cpu, c, 1, a.cpuFrames);
      if (gpu) gpu->setVolume(d.volume);
      const BenchResult gn = runGpu(d, "none", baseOptions(side, side));
      BenchResult best = gn;
      for (const std::string v : {"conservative/cpu", "conservative/gpu"}) {
        const BenchResult r = runGpu(d, v, baseOptions(side, side));
        if (r.ok() && (!best.ok() || r.frameMs < best.frameMs)) best = r;
      }
      const double cpuBest = std::min(cn.ok() ? cn.frameMs : 1e30, cc.ok() ? cc.frameMs : 1e30);
      const double speedup = best.ok() && cpuBest < 1e30 ? cpuBest / best.frameMs : 0;
      Json j = Json::object();
      j.add("dataset", d.name).add("cpu", cpu->deviceName());
      j.add("cpuNone", toJson(cn)).add("cpuConservative", toJson(cc));
      j.add("gpuNone", toJson(gn)).add("gpuBest", toJson(best)).add("speedup", speedup);
      arr.push(j);
      report.row({d.name, fmt(cn.frameMs, 1), fmt(cc.frameMs, 1), fmt(gn.frameMs, 3),
                  fmt(best.frameMs, 3), best.variant, fmt(speedup, 1) + "x"});
    }
    results.add("cpu", arr);
  }

  void balance(const Dataset& d) {
    Json arr = Json::array();
    report.section("Balance: stage-1 rays/s vs threads, against the GPU's consumption (" + d.name +
                       ", " + std::to_string(a.image) + "^2, conservative)",
                   {"threads", "stage-1 rays/s (serial)", "pipelined frame ms", "GPU wait ms",
                    "overlap", "GPU consumes regions/s"});
    if (gpu) gpu->setVolume(d.volume);
    const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
    std::vector<int> threads{1, 2, 4, 8, 12, 16};
    if (hw > 16) threads.push_back(hw);
    threads.erase(std::remove_if(threads.begin(), threads.end(), [&](int t) { return t > hw; }),
                  threads.end());
    const BenchResult g = runGpu(d, "conservative/gpu", baseOptions(a.image, a.image));
    const double gpuStage1Rate = g.ok() && g.stage1Ms > 0 ? g.stage1Rays / (g.stage1Ms * 1e-3) : 0;
    for (int t : threads) {
      if (overTime("balance/" + std::to_string(t))) break;
      RenderOptions o = baseOptions(a.image, a.image);
      o.streaming.workers = t;
      const BenchResult s = runGpu(d, "conservative/cpu-serial", o);
      const BenchResult p = runGpu(d, "conservative/cpu", o);
      const double rate = s.ok() && s.stage1Ms > 0 ? s.stage1Rays / (s.stage1Ms * 1e-3) : 0;
      const double consume = p.ok() && p.stage2Ms > 0 ? p.regions / (p.stage2Ms * 1e-3) : 0;
      Json j = Json::object();
      j.add("threads", t).add("stage1RaysPerS", rate).add("gpuRegionsPerS", consume);
      j.add("serial", toJson(s)).add("pipelined", toJson(p));
      arr.push(j);
      report.row({std::to_string(t), fmt(rate / 1e6, 3) + " M", fmt(p.frameMs), fmt(p.gpuWaitMs, 3),
                  fmt(p.overlap, 2), fmt(consume / 1e6, 2) + " M"});
    }
    Json b = Json::object();
    b.add("dataset", d.name).add("rows", arr).add("gpuStage1", toJson(g));
    b.add("gpuStage1RaysPerS", gpuStage1Rate);
    results.add("balance", b);
    report.note("GPU stage 1 on the same frame: " + fmt(gpuStage1Rate / 1e6, 1) +
                " M traversals/s (" + fmt(g.stage1Ms, 3) + " ms for " +
                std::to_string(g.stage1Rays) + " regions).");
  }

  void units(const Dataset& d) {
    Json arr = Json::array();
    report.section("Pipeline shape (" + d.name + ", " + std::to_string(a.image) +
                       "^2, conservative, stage 1 on the CPU)",
                   {"unit tiles", "streams", "k", "units", "frame ms", "stage 1 ms", "stage 2 ms",
                    "GPU wait ms", "overlap", "samples"});
    if (gpu) gpu->setVolume(d.volume);
    struct Shape {
      int unitTiles, streams, k;
    };
    std::vector<Shape> shapes;
    for (int n : {33, 66, 132, 264, 528, 1056, 2112, 4224, 0})
      shapes.push_back({n, 0, 4});
    for (int s : {1, 4})
      shapes.push_back({0, s, 4});
    for (int k : {2, 8})
      shapes.push_back({0, 0, k});
    for (const Shape& sh : shapes) {
      if (overTime("units")) break;
      RenderOptions o = baseOptions(a.image, a.image);
      o.streaming.unitTiles = sh.unitTiles;
      o.streaming.streams = sh.streams;
      o.regionSize = sh.k;
      o.tileHeight = std::max(4, sh.k);
      const BenchResult r = runGpu(d, "conservative/cpu", o);
      Json j = toJson(r);
      j.add("requestedUnitTiles", sh.unitTiles).add("requestedStreams", sh.streams);
      arr.push(j);
      report.row({sh.unitTiles ? std::to_string(sh.unitTiles)
                               : "auto (" + std::to_string(r.unitTiles) + ")",
                  sh.streams ? std::to_string(sh.streams) : "auto", std::to_string(sh.k),
                  std::to_string(r.units), r.ok() ? fmt(r.frameMs) : "error: " + r.error,
                  fmt(r.stage1Ms), fmt(r.stage2Ms, 3), fmt(r.gpuWaitMs, 3), fmt(r.overlap, 2),
                  std::to_string(r.samples)});
    }
    results.add("units", arr);
  }
};

std::string utcNow() {
  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return date;
}

int runBench(const BenchArgs& args) {
  Bench b;
  b.a = args;
  const std::set<std::string> want = [&] {
    const auto v = split(args.experiments, ',');
    return std::set<std::string>(v.begin(), v.end());
  }();
  for (const std::string& e : want) {
    static const std::set<std::string> known{"datasets", "volume",  "screen",
                                             "cpu",      "balance", "units"};
    if (!known.count(e)) {
      throw Error(
          ErrorKind::Usage,
          "--experiments: expected datasets,volume,screen,cpu,balance,units; found '" + e + "'");
    }
  }
  b.cpu = Renderer::create(Backend::Cpu);
  try {
    b.gpu = Renderer::create(Backend::Cuda);
  } catch (const std::exception& e) {
    b.gpuError = e.what();
    std::fprintf(stderr, "bench: no GPU: %s (GPU figures are left out)\n", e.what());
  }
  std::filesystem::create_directories(args.out);

  std::vector<Dataset> sets;
  if (!args.noProcedural) {
    sets.push_back({"phantom256", std::make_shared<Volume>(sheppLogan(256)), "phantom"});
    sets.push_back({"blobs256", std::make_shared<Volume>(sparseBlobs(256, 24, 7)), "cool-warm"});
  }
  if (!args.datasets.empty()) {
    for (Dataset& d : loadManifest(args.datasets))
      sets.push_back(std::move(d));
  }
  if (sets.empty()) throw Error(ErrorKind::Usage, "bench: no datasets");
  const Dataset* focus = &sets.front();
  for (const Dataset& d : sets) {
    if (d.name == "bonsai") focus = &d;
  }

  const std::string device = b.gpu ? b.gpu->deviceName() : "none (" + b.gpuError + ")";
  std::printf("device: %s\ncpu: %s (%u hardware threads)\ndate: %s\ncommand: %s\n", device.c_str(),
              b.cpu->deviceName().c_str(), std::thread::hardware_concurrency(), utcNow().c_str(),
              args.command.c_str());
  Json dsets = Json::array();
  for (const Dataset& d : sets) {
    const Dims dm = d.volume->dims();
    Json j = Json::object();
    j.add("name", d.name).add("tf", d.tf).add("type", std::string(toString(d.volume->type())));
    j.add("dims", std::to_string(dm.x) + "x" + std::to_string(dm.y) + "x" + std::to_string(dm.z));
    dsets.push(j);
  }

  // Most telling first: a time limit cuts the tail.
  if (want.count("datasets")) b.datasets(sets);
  if (want.count("cpu")) b.cpuVsGpu(sets);
  if (want.count("balance")) b.balance(*focus);
  if (want.count("volume")) {
    std::vector<int> sizes;
    for (int n = 64; n <= args.maxVolume; n *= 2)
      sizes.push_back(n);
    b.sweep("volume", "fps vs volume size (phantom, " + std::to_string(args.image) + "^2)", sizes,
            true, nullptr);
  }
  if (want.count("screen")) {
    std::vector<int> sizes;
    for (int n = 256; n <= args.maxScreen; n *= 2)
      sizes.push_back(n);
    b.sweep("screen", "fps vs screen size (" + focus->name + ")", sizes, false, focus);
  }
  if (want.count("units")) b.units(*focus);

  Json top = Json::object();
  top.add("device", device).add("cpu", b.cpu->deviceName());
  top.add("hardwareThreads", int(std::thread::hardware_concurrency()));
  top.add("date", utcNow()).add("command", args.command).add("datasets", dsets);
  top.add("frames", args.frames).add("warmup", args.warmup).add("image", args.image);
  top.add("results", b.results).add("timelines", b.timelines).add("skipped", b.skippedList);
  const std::string jsonPath = args.out + "/bench.json", mdPath = args.out + "/bench.md";
  writeFileAtomically(jsonPath, top.str() + "\n", "--out");
  std::ostringstream m;
  m << "# volcast bench\n\n- device: " << device << "\n- cpu: " << b.cpu->deviceName() << " ("
    << std::thread::hardware_concurrency() << " hardware threads)\n- date: " << utcNow()
    << "\n- command: `" << args.command << "`\n- frames: median of " << args.frames << " after "
    << args.warmup << " warm-up (CPU backend: " << args.cpuFrames
    << "); work lists rebuilt every frame unless the variant says reuse\n"
    << b.report.markdown();
  writeFileAtomically(mdPath, m.str(), "--out");
  std::printf("\nwrote %s and %s (%.0f s)\n", jsonPath.c_str(), mdPath.c_str(),
              std::chrono::duration<double>(Clock::now() - b.start).count());
  return 0;
}

void addBenchCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Reproduce the seed's experiments (GPU and CPU)");
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cmd->add_option("--out", args->out, "Output folder for bench.json and bench.md")
      ->capture_default_str();
  cmd->add_option("--datasets", args->datasets,
                  "Manifest of raw volumes: name path X Y Z type headerBytes sx sy sz [tf]");
  cmd->add_option("--experiments", args->experiments, "Comma-separated subset")
      ->capture_default_str();
  addRangedOption(*cmd, "--frames", args->frames, "Timed GPU frames per configuration", 1, 1000);
  addRangedOption(*cmd, "--cpu-frames", args->cpuFrames, "Timed CPU-backend frames", 1, 1000);
  addRangedOption(*cmd, "--warmup", args->warmup, "Untimed frames first", 0, 100);
  addQuietFlag(*cmd, args->quiet);
  addRangedOption(*cmd, "--image", args->image, "Image side for the per-dataset experiments", 1,
                  16384);
  addRangedOption(*cmd, "--max-volume", args->maxVolume, "Largest phantom side of the volume sweep",
                  64, 1024);
  addRangedOption(*cmd, "--max-screen", args->maxScreen, "Largest image side of the screen sweep",
                  256, 16384);
  cmd->add_option("--time-limit", args->timeLimit, "Seconds; later experiments are skipped")
      ->capture_default_str();
  cmd->add_flag("--no-procedural", args->noProcedural, "Only the manifest's datasets");
  cmd->callback([&action, args] {
    // The effective command (every setting spelled out), for the results' record.
    const BenchArgs& a = *args;
    args->command =
        "volcast bench --out " + a.out + (a.datasets.empty() ? "" : " --datasets " + a.datasets) +
        " --experiments " + a.experiments + " --frames " + std::to_string(a.frames) +
        " --cpu-frames " + std::to_string(a.cpuFrames) + " --warmup " + std::to_string(a.warmup) +
        " --image " + std::to_string(a.image) + " --max-volume " + std::to_string(a.maxVolume) +
        " --max-screen " + std::to_string(a.maxScreen) + " --time-limit " + fmt(a.timeLimit, 0) +
        (a.noProcedural ? " --no-procedural" : "");
    action = [args] { return runBench(*args); };
  });
}

const CommandRegistration kRegisterBench(40, addBenchCommand);

}  // namespace

}  // namespace volcast::cli
