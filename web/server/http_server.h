// The HTTP + WebSocket front of `volcast serve` (Boost.Beast, one io thread): GET of the embedded
// page's files, and /ws, where each client gets its own view state in the RenderService.
// Refuses other methods and paths, foreign Host headers on a loopback bind (DNS rebinding) and
// foreign Origins on /ws (other web sites' pages), and holds every client to the Limits.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "server/limits.h"
#include "server/render_service.h"
#include "server/view_state.h"

namespace volcast::web {

struct ServerOptions {
  std::string host = "127.0.0.1";
  uint16_t port = 8080;  // 0: any free port (see Server::port)
  Limits limits;
  std::string volumeName;  // shown on the page
  int maxHttpConnections = 256;
  bool log = true;            // one line per WebSocket client to stderr
  bool handleSignals = true;  // SIGINT / SIGTERM stop run()
};

class Server {
 public:
  // Binds and listens at once; throws Error(Usage) for a bad host, Error(Runtime) when the
  // address cannot be bound.
  Server(ServerOptions options, std::shared_ptr<RenderService> render, ViewState initial);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  uint16_t port() const;
  std::string url() const;  // http://host:port/
  // Serves until stop() (any thread) or, with handleSignals, SIGINT / SIGTERM.
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volcast::web
