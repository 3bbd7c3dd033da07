// volcast serve: the interactive viewer in the browser (HTTP + WebSocket on one port), of one
// volume or of a time series (FILE...: the page's time slider moves through its steps).
#include <cstdio>
#include <filesystem>

#include "arg_parsing.h"
#include "commands.h"
#include "series_source.h"
#include "server/http_server.h"
#include "server/render_service.h"
#include "volcast/error.h"
#include "volcast/renderer.h"
#include "volume_source.h"

namespace volcast::cli {

namespace {

struct ServeArgs {
  VolumeSourceArgs source;
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string backend = "auto", tf = "ct-soft-bone", ess = "none";
  float step = 0.5f;
  int threads = 0, maxSide = 1024, maxClients = 32;
  double interactiveMs = 40, refineMs = 150;
  bool quiet = false;
};

Backend parseServeBackend(const std::string& s) {
  if (s == "cpu") return Backend::Cpu;
  if (s == "cuda") return Backend::Cuda;
  if (s == "auto") return Backend::Auto;
  throw Error(ErrorKind::Usage, "--backend: expected cpu|cuda|auto, found '" + s + "'");
}

int runServe(const ServeArgs& a) {
  const auto ess = parseEssMode(a.ess);
  if (!ess) {
    throw Error(ErrorKind::Usage,
                "--ess: expected none|corners|conservative, found '" + a.ess + "'");
  }
  web::ViewState initial;
  initial.step = a.step;
  initial.tf = std::make_shared<const TransferFunction>(TransferFunction::fromSpec(a.tf));
  const Backend backend = parseServeBackend(a.backend);
  std::unique_ptr<Renderer> renderer = Renderer::create(backend);

  // One volume, or a series whose steps the viewers move through (its one TF window).
  const auto steps = std::make_shared<const SourceSteps>(SourceSteps::open(a.source));
  std::shared_ptr<Volume> volume = steps->load(0);
  web::TimeSeries series;
  if (steps->size() > 1) {
    TransferFunction tf = *initial.tf;
    tf.window = steps->window(tf);
    initial.tf = std::make_shared<const TransferFunction>(tf);
    series.steps = steps->size();
    series.load = [steps](int64_t t) {
      return std::shared_ptr<const Volume>(steps->load(t, false));
    };
    series.makeRenderer = [backend] { return Renderer::create(backend); };
  }
  const Dims d = volume->dims();
  const std::string dims =
      std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
  web::ServerOptions options;
  options.host = a.host;
  options.port = uint16_t(a.port);
  options.limits.maxSide = a.maxSide;
  options.limits.maxClients = a.maxClients;
  options.limits.timeSteps = steps->size();
  options.log = !a.quiet;
  options.volumeName = a.source.file.empty()
                           ? "demo phantom (Shepp-Logan " + dims + ")"
                           : std::filesystem::path(a.source.file).filename().string();
  if (steps->size() > 1) options.volumeName += ", " + std::to_string(steps->size()) + " steps";
  web::RenderSettings settings;
  settings.threads = a.threads;
  settings.interactiveTargetMs = a.interactiveMs;
  settings.refineDelayMs = a.refineMs;
  settings.ess = *ess;
  auto service = std::make_shared<web::RenderService>(volume, std::move(renderer), settings,
                                                      std::move(series));
  web::Server server(options, service, initial);
  std::printf("volcast serve: %s\n  volume %s, %s %s; backend %s (%s)\n  Ctrl-C stops it\n",
              server.url().c_str(), options.volumeName.c_str(), dims.c_str(),
              std::string(toString(volume->type())).c_str(), service->backendName().c_str(),
              service->deviceName().c_str());
  std::fflush(stdout);
  server.run();
  std::printf("volcast serve: stopped\n");
  return 0;
}

void addServeCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "Explore a volume in the browser: HTTP + WebSocket viewer on one port");
  addSeriesSourceOptions(*cmd, args->source);
  cmd->add_option("--host", args->host,
                  "Address to listen on (default loopback only; 0.0.0.0 exposes it to the network)")
      ->capture_default_str();
  addRangedOption(*cmd, "--port", args->port, "TCP port (0 = any free port)", 0, 65535);
  cmd->add_option("--backend", args->backend, "cpu | cuda | auto")->capture_default_str();
  cmd->add_option("--threads", args->threads, "CPU threads (0 = all)")->capture_default_str();
  cmd->add_option("--ess", args->ess,
                  "Empty-space skipping: none | corners | conservative (where the backend has it)")
      ->capture_default_str();
  cmd->add_option("--tf", args->tf, "Initial transfer function: a preset or a JSON file")
      ->capture_default_str();
  addRangedOption(*cmd, "--step", args->step, "Initial sample distance in voxels", 0.1, 8.0);
  addRangedOption(*cmd, "--max-side", args->maxSide,
                  "Largest image width or height a client may ask", 16, 4096);
  addRangedOption(*cmd, "--max-clients", args->maxClients, "Viewers connected at once", 1, 1024);
  addRangedOption(*cmd, "--interactive-ms", args->interactiveMs,
                  "Render budget of a frame while the view moves (sets the coarse scale)", 1.0,
                  10000.0);
  addRangedOption(*cmd, "--refine-ms", args->refineMs,
                  "Quiet time after the last input before the full-quality frame", 0.0, 10000.0);
  cmd->add_flag("--quiet", args->quiet, "No line per connecting or leaving viewer");
  cmd->callback([&action, args] { action = [args] { return runServe(*args); }; });
}

const CommandRegistration kRegisterServe(40, addServeCommand);

}  // namespace

}  // namespace volcast::cli
