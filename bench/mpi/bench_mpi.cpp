// Data-parallel rendering benchmark (docs/distributed.md), run under mpirun: each rank reads
// its part of a raw file in ranges, then per image size one warm-up frame and --frames timed
// frames; per frame the slowest (and fastest) rank's local render, the ranks' CPU time (max,
// sum), rank 0's composite (wall, and IceT's own time) and the bytes the busiest rank sent. Rank 0
// prints a table row per size and appends JSON lines. A second form writes the procedural volume
// the runs read:
//   mpirun -np N bench_mpi FILE --dims X,Y,Z [--type u8] [--sizes 512,1024] [--frames 5]
//                          [--mode dvr|mip|iso] [--camera AZ,EL] [--threads T] [--json PATH]
//   bench_mpi --write FILE --n N        (the 12-Gaussian u8 field of issue 11, N^3)
#include <mpi.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "volcast/distributed.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/mapped_volume.h"
#include "volcast_testing/procedural.h"

namespace {

struct Args {
  std::string file, write, json = "bench_mpi.json", mode = "dvr", type = "u8";
  std::vector<long> dims, sizes{512}, camera{30, 20};
  int frames = 5, threads = 0, n = 0;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "bench_mpi: %s (see the top of bench/mpi/bench_mpi.cpp)\n", why.c_str());
  std::exit(1);
}

std::vector<long> numbers(const std::string& flag, const std::string& s) {
  std::vector<long> out;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');) {
    char* end = nullptr;
    out.push_back(std::strtol(t.c_str(), &end, 10));
    if (t.empty() || *end) usage(flag + ": expected whole numbers, found '" + s + "'");
  }
  return out;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f[0] != '-') {
      a.file = f;
      continue;
    }
    if (i + 1 >= argc) usage(f + ": missing value");
    const std::string v = argv[++i];
    if (f == "--dims")
      a.dims = numbers(f, v);
    else if (f == "--type")
      a.type = v;
    else if (f == "--sizes")
      a.sizes = numbers(f, v);
    else if (f == "--camera")
      a.camera = numbers(f, v);
    else if (f == "--frames")
      a.frames = int(numbers(f, v).at(0));
    else if (f == "--threads")
      a.threads = int(numbers(f, v).at(0));
    else if (f == "--mode")
      a.mode = v;
    else if (f == "--json")
      a.json = v;
    else if (f == "--write")
      a.write = v;
    else if (f == "--n")
      a.n = int(numbers(f, v).at(0));
    else
      usage("unknown option " + f);
  }
  return a;
}

// The field is made in memory (1 GiB at 1024^3) and written as raw.
int writeVolume(const Args& a) {
  if (a.n < 8) usage("--write needs --n >= 8");
  const volcast::Volume v = volcast::testing::gaussianField(a.n);
  std::ofstream out(a.write, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.byteSize()));
  if (!out) usage("cannot write " + a.write);
  std::printf("wrote %s: %d^3 u8 (--dims %d,%d,%d --type u8)\n", a.write.c_str(), a.n, a.n, a.n,
              a.n);
  return 0;
}

double cpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

// Per frame: rank 0's view of the job.
struct Series {
  std::vector<double> frame, render, renderMin, cpuMax, cpuSum, compose, icet, icetComposite, bytes,
      bytesTotal;
  void add(const volcast::DistributedStats& st, double cpuMaxMs, double cpuSumMs) {
    frame.push_back(st.totalMs);
    render.push_back(st.renderMsMax);
    renderMin.push_back(st.renderMsMin);
    cpuMax.push_back(cpuMaxMs);
    cpuSum.push_back(cpuSumMs);
    compose.push_back(st.compositeWallMs);
    icet.push_back(st.icetMs);
    icetComposite.push_back(st.icetCompositeMs);
    bytes.push_back(double(st.bytesSentMax));
    bytesTotal.push_back(double(st.bytesSentTotal));
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace volcast;
  const Args a = parse(argc, argv);
  if (!a.write.empty()) return writeVolume(a);
  if (a.file.empty() || a.dims.size() != 3) usage("needs FILE and --dims X,Y,Z");
  try {
    MpiSession s;
    RenderOptions o;
    o.mode = *parseRenderMode(a.mode);
    o.threads = a.threads;
    o.ess = EssMode::Conservative;
    RawParams raw;
    raw.dims = {a.dims[0], a.dims[1], a.dims[2]};
    raw.type = *parseVoxelType(a.type);
    PartReaders readers;
    readers.mapWhole = [&] { return mapRawVolume(a.file, raw); };
    const auto t0 = std::chrono::steady_clock::now();
    auto v = std::make_shared<DistributedVolume>(distributeVolume(s, readers, ghostLayersFor(o)));
    const double readMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    DistributedRenderer r(s, Backend::Cpu);
    r.setVolume(v);
    const Volume whole = v->wholeGeometry();
    const Camera cam = Camera::orbit(whole, float(a.camera[0]), float(a.camera[1]));
    const TransferFunction tf = TransferFunction::preset("ct-soft-bone");
    if (s.rank() == 0) {
      std::printf("%5s %6s %9s %9s %9s %9s %9s %9s %9s %10s  (%s, %lldx%lldx%lld, read %.0f ms)\n",
                  "ranks", "image", "frame", "render", "(min)", "cpu max", "cpu sum", "compose",
                  "IceT", "KiB/rank", a.mode.c_str(), (long long)raw.dims.x, (long long)raw.dims.y,
                  (long long)raw.dims.z, readMs);
    }
    for (long size : a.sizes) {
      o.width = o.height = int(size);
      DistributedStats st;
      r.render(cam, tf, o, &st);  // warm-up: the fast path's padded copy, the skip grid
      Series m;
      for (int f = 0; f < a.frames; ++f) {
        const double cpu0 = cpuMs();
        r.render(cam, tf, o, &st);
        // CPU time of each rank's frame (all its threads): steadier than wall time on a
        // shared machine; the sum over ranks is the work, the max the critical path.
        const double cpu = cpuMs() - cpu0;
        double cpuMax = 0, cpuSum = 0;
        MPI_Reduce(&cpu, &cpuMax, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
        MPI_Reduce(&cpu, &cpuSum, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
        m.add(st, cpuMax, cpuSum);
      }
      if (s.rank() != 0) continue;
      std::printf("%5d %6ld %9.1f %9.1f %9.1f %9.1f %9.1f %9.2f %9.2f %10.1f\n", s.size(), size,
                  median(m.frame), median(m.render), median(m.renderMin), median(m.cpuMax),
                  median(m.cpuSum), median(m.compose), median(m.icet), median(m.bytes) / 1024.0);
      nlohmann::json j = {{"ranks", s.size()},
                          {"image", size},
                          {"volume", a.dims},
                          {"type", a.type},
                          {"mode", a.mode},
                          {"frames", a.frames},
                          {"frame_ms", median(m.frame)},
                          {"render_ms_max", median(m.render)},
                          {"render_ms_min", median(m.renderMin)},
                          {"cpu_ms_max", median(m.cpuMax)},
                          {"cpu_ms_sum", median(m.cpuSum)},
                          {"composite_wall_ms", median(m.compose)},
                          {"icet_ms", median(m.icet)},
                          {"icet_composite_ms", median(m.icetComposite)},
                          {"bytes_sent_max", median(m.bytes)},
                          {"bytes_sent_total", median(m.bytesTotal)},
                          {"strategy", st.strategy},
                          {"read_ms", readMs},
                          {"threads_per_rank", st.local.threads},
                          {"device", r.deviceName()}};
      std::ofstream(a.json, std::ios::app) << j.dump() << "\n";
    }
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_mpi: %s\n", e.what());
    return exitCodeFor(e.kind());
  }
}
