// volcast's side of the VTK comparison (issue 12; bench/cpu/cpu_vs_vtk.sh runs both): the peer
// workload -- the 256^3 u8 12-Gaussian field (testing::gaussianField), the peer TF, the eye on
// the -z axis at twice the box width, 53.13 degrees of field of view (testing/peer_workload.h)
// -- at 512^2, per mode, thread count, sample distance, CPU path and skipping mode. Per
// configuration: --warmup renders, then the median of --reps timed renders (wall time of
// Renderer::render: frame set-up, stage 1 and stage 2, as VTK's draw is timed). Work lists and
// skip grids are rebuilt every frame, as a moving camera needs. Prints a table and writes JSON.
//   bench_cpu_peer_bench [--write-raw PATH] [--raw PATH] [--n 256] [--size 512]
//     [--steps 1.28,1.0,0.5] [--threads 2,1] [--modes dvr,dvr-shaded,mip,iso]
//     [--paths fast,reference] [--ess conservative,none] [--reps 7] [--warmup 2]
//     [--termination 0.9922] [--iso 127.5] [--png PREFIX] [--json PATH]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_stats.h"
#include "cuda/bench_args.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/renderer.h"
#include "volcast_testing/peer_workload.h"
#include "volcast_testing/procedural.h"

namespace {

using namespace volcast;
using bench::median;
using bench::processCpuMs;

struct Args {
  std::string writeRaw, raw, png, json = "cpu_peer_bench.json", command;
  std::string view = "z";  // z: the peer's; x or y: the same distance along that axis; oblique
  int n = 256, size = 512, reps = 7, warmup = 2;
  // VTK's fixed-point caster stops a ray when its remaining opacity falls below 255/32768.
  float termination = 1.0f - 255.0f / 32768.0f, iso = 127.5f, shininess = 32.0f;
  std::vector<float> steps{1.28f, 1.0f, 0.5f};
  std::vector<int> threads{2, 1};
  std::vector<std::string> modes{"dvr", "dvr-shaded", "mip", "iso"}, paths{"fast", "reference"},
      ess{"conservative", "none"};
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    out.push_back(item);
  return out;
}

Args parse(int argc, char** argv) {
  using F = bench::Flag<Args>;
  static const std::vector<F> kFlags = {
      {"--write-raw", [](Args& a, const char* v) { a.writeRaw = v; }},
      {"--raw", [](Args& a, const char* v) { a.raw = v; }},
      {"--n", [](Args& a, const char* v) { a.n = std::stoi(v); }},
      {"--size", [](Args& a, const char* v) { a.size = std::stoi(v); }},
      {"--reps", [](Args& a, const char* v) { a.reps = std::max(1, std::stoi(v)); }},
      {"--warmup", [](Args& a, const char* v) { a.warmup = std::max(0, std::stoi(v)); }},
      {"--termination", [](Args& a, const char* v) { a.termination = std::stof(v); }},
      {"--shininess", [](Args& a, const char* v) { a.shininess = std::stof(v); }},
      {"--iso", [](Args& a, const char* v) { a.iso = std::stof(v); }},
      {"--steps",
       [](Args& a, const char* v) {
         a.steps.clear();
         for (const std::string& s : split(v))
           a.steps.push_back(std::stof(s));
       }},
      {"--threads",
       [](Args& a, const char* v) {
         a.threads.clear();
         for (const std::string& s : split(v))
           a.threads.push_back(std::stoi(s));
       }},
      {"--modes", [](Args& a, const char* v) { a.modes = split(v); }},
      {"--paths", [](Args& a, const char* v) { a.paths = split(v); }},
      {"--ess", [](Args& a, const char* v) { a.ess = split(v); }},
      {"--view", [](Args& a, const char* v) { a.view = v; }},
      {"--png", [](Args& a, const char* v) { a.png = v; }},
      {"--json", [](Args& a, const char* v) { a.json = v; }}};
  Args a;
  bench::BenchArgs in(argc, argv);
  a.command = in.commandLine();
  while (in.next()) {
    if (!bench::applyFlag(kFlags, a, in)) {
      std::fprintf(stderr, "bench_cpu_peer_bench: unknown option %s\n", in.flag().c_str());
      std::exit(1);
    }
  }
  return a;
}

std::shared_ptr<Volume> peerVolume(const Args& a) {
  if (a.raw.empty()) return std::make_shared<Volume>(testing::gaussianField(a.n));
  Volume v = Volume::allocate({a.n, a.n, a.n}, VoxelType::U8, a.raw);
  std::ifstream in(a.raw, std::ios::binary);
  in.read(reinterpret_cast<char*>(v.mutableData()), std::streamsize(v.byteSize()));
  if (!in)
    throw Error(ErrorKind::BadInput,
                a.raw + ": expected " + std::to_string(v.byteSize()) + " bytes of u8 voxels");
  return std::make_shared<Volume>(std::move(v));
}

RenderOptions optionsFor(const Args& a, const std::string& mode, int threads, float step,
                         const std::string& path, const std::string& ess) {
  RenderOptions o;
  o.width = o.height = a.size;
  o.stepVoxels = step;
  o.threads = threads;
  o.terminationAlpha = a.termination;
  o.mode = mode == "mip" ? RenderMode::Mip : (mode == "iso" ? RenderMode::Iso : RenderMode::Dvr);
  o.shading = mode == "dvr-shaded" || mode == "iso";
  o.isoValue = a.iso;
  o.shininess = a.shininess;
  o.ess = *parseEssMode(ess);
  o.cpuPath = *parseCpuPath(path);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  if (!a.writeRaw.empty()) {
    const Volume v = testing::gaussianField(a.n);
    std::ofstream out(a.writeRaw, std::ios::binary);
    out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.byteSize()));
    if (!out) return 3;
    std::printf("wrote %s (%d^3 u8 gaussian field)\n", a.writeRaw.c_str(), a.n);
    return 0;
  }
  const std::shared_ptr<Volume> volume = peerVolume(a);
  auto renderer = Renderer::create(Backend::Cpu);
  renderer->setVolume(volume);
  Camera camera = testing::peerCamera(*volume);
  if (a.view != "z") {  // the same distance from the centre, along another direction
    const std::array<float, 3> c = camera.target;
    const float d = c[2] - camera.eye[2];
    const float s = a.view == "oblique" ? d / std::sqrt(3.0f) : d;
    const std::array<float, 3> dir = a.view == "x"   ? std::array<float, 3>{d, 0, 0}
                                     : a.view == "y" ? std::array<float, 3>{0, d, 0}
                                                     : std::array<float, 3>{s, s * 0.8f, s * 1.2f};
    camera = Camera::lookAt(
        {c[0] - dir[0], c[1] - dir[1], c[2] - dir[2]}, c,
        a.view == "y" ? std::array<float, 3>{0, 0, 1} : std::array<float, 3>{0, 1, 0},
        camera.fovYDegrees);
  }
  const TransferFunction tf = testing::peerTransferFunction();
  std::printf("volcast: %d^3 u8 gaussian field, %dx%d, peer TF and camera, termination %.4f\n", a.n,
              a.size, a.size, a.termination);
  std::printf("device: %s, %u hardware threads\ncommand: %s\n\n", renderer->deviceName().c_str(),
              std::thread::hardware_concurrency(), a.command.c_str());
  std::printf("%-11s %3s %5s %-10s %-13s %8s %8s %8s %8s %7s %9s %8s %5s\n", "mode", "thr", "step",
              "path", "ess", "ms", "cpu ms", "stage1", "stage2", "Msamp", "Msamp/s", "skipped",
              "lanes");
  nlohmann::json runs = nlohmann::json::array();
  for (const std::string& mode : a.modes) {
    for (const int threads : a.threads) {
      for (const float step : a.steps) {
        for (const std::string& path : a.paths) {
          for (const std::string& ess : a.ess) {
            const RenderOptions o = optionsFor(a, mode, threads, step, path, ess);
            RenderStats s;
            Image img;
            for (int i = 0; i < a.warmup; ++i)
              img = renderer->render(camera, tf, o, &s);
            std::vector<double> wall, cpu, stage1, stage2;
            for (int i = 0; i < a.reps; ++i) {
              const auto t0 = std::chrono::steady_clock::now();
              const double c0 = processCpuMs();
              img = renderer->render(camera, tf, o, &s);
              cpu.push_back(processCpuMs() - c0);
              wall.push_back(
                  std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                      .count());
              stage1.push_back(s.stage1Ms);
              stage2.push_back(s.stage2Ms);
            }
            const double ms = median(wall), ms2 = median(stage2);
            std::printf(
                "%-11s %3d %5.2f %-10s %-13s %8.1f %8.1f %8.2f %8.1f %7.2f %9.1f %7.1f%% %5.2f "
                "%s\n",
                mode.c_str(), s.threads, step, path.c_str(), ess.c_str(), ms, median(cpu),
                median(stage1), ms2, double(s.samples) * 1e-6, double(s.samples) / (ms2 * 1e3),
                100 * s.skippedFraction, s.laneUtilisation, s.cpuPath.c_str());
            std::fflush(stdout);
            runs.push_back({{"mode", mode},
                            {"threads", s.threads},
                            {"step", step},
                            {"path", path},
                            {"cpu_path", s.cpuPath},
                            {"ess", ess},
                            {"ms_median", ms},
                            {"ms_all", wall},
                            {"cpu_ms_median", median(cpu)},
                            {"cpu_ms_all", cpu},
                            {"stage1_ms_median", median(stage1)},
                            {"stage2_ms_median", ms2},
                            {"samples", s.samples},
                            {"samples_per_s_stage2", double(s.samples) / (ms2 * 1e-3)},
                            {"skipped_fraction", s.skippedFraction},
                            {"lane_utilisation", s.laneUtilisation}});
            if (!a.png.empty() && ess == a.ess.front()) {
              std::ostringstream name;
              name << a.png << "volcast-" << mode << "-t" << threads << "-s" << step << "-" << path
                   << ".png";
              writeImage(name.str(), img, 8);
            }
          }
        }
      }
    }
  }
  const nlohmann::json doc = {{"benchmark", "cpu_peer_bench"},
                              {"command", a.command},
                              {"cpu", renderer->deviceName()},
                              {"hardware_threads", std::thread::hardware_concurrency()},
                              {"volume", {{"name", "gaussian field"}, {"n", a.n}, {"type", "u8"}}},
                              {"image", a.size},
                              {"termination", a.termination},
                              {"iso_value", a.iso},
                              {"warmup", a.warmup},
                              {"reps", a.reps},
                              {"runs", runs}};
  std::ofstream out(a.json);
  out << doc.dump(2) << "\n";
  if (!out) return 3;
  std::printf("\nwrote %s\n", a.json.c_str());
  return 0;
}
