// The bounds the server enforces on what clients may ask of it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace volcast::web {

struct Limits {
  std::size_t maxMessageBytes = 64 * 1024;  // one WebSocket message from a client
  std::size_t maxHttpHeaderBytes = 8 * 1024;
  int maxJsonDepth = 8;  // nesting of a client message
  int maxSide = 1024;    // image width or height a client may ask for
  int minSide = 16;
  int maxTfPoints = 256;              // control points of a client's transfer function
  double maxMessagesPerSecond = 100;  // sustained rate per client
  double burstMessages = 200;         // bucket size
  int maxClients = 32;                // WebSocket sessions at once
  int maxQueuedTextMessages = 32;     // per client; further error notes are dropped
  int64_t timeSteps = 1;              // steps of the served series: a client's time is below
};

}  // namespace volcast::web
