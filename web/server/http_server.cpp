#include "server/http_server.h"

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cctype>
#include <cstdio>
#include <deque>
#include <optional>

#include "server/histogram.h"
#include "server/page_assets.h"
#include "server/protocol.h"
#include "server/rate_limiter.h"
#include "volcast/error.h"

namespace volcast::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

constexpr const char* kContentSecurityPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

// What every session shares: options, the render service, the hello text, the counters.
struct Context {
  ServerOptions options;
  std::shared_ptr<RenderService> render;
  ViewState initial;
  std::string hello;
  bool loopbackOnly = true;
  std::atomic<int> webSockets{0}, httpConnections{0};
};

void log(const Context& ctx, const std::string& line) {
  if (ctx.options.log) std::fprintf(stderr, "volcast serve: %s\n", line.c_str());
}

// "host:port" or "[v6]:port" -> host, lower-cased.
std::string hostName(std::string_view hostHeader) {
  std::string h(hostHeader);
  if (!h.empty() && h.front() == '[') {
    const auto end = h.find(']');
    h = end == std::string::npos ? h : h.substr(0, end + 1);
  } else if (const auto colon = h.rfind(':'); colon != std::string::npos) {
    h = h.substr(0, colon);
  }
  for (char& c : h)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return h;
}

bool isLoopbackName(const std::string& host) {
  return host == "localhost" || host == "127.0.0.1" || host == "[::1]";
}

Response textResponse(const Request& req, http::status status, std::string text) {
  Response res{status, req.version()};
  res.set(http::field::server, "volcast");
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.keep_alive(req.keep_alive());
  res.body() = std::move(text) + "\n";
  res.prepare_payload();
  return res;
}

// Answers a plain HTTP request: only GET and HEAD of the embedded page's files.
Response answer(const Request& req, const Context& ctx) {
  if (ctx.loopbackOnly && !isLoopbackName(hostName(req[http::field::host]))) {
    return textResponse(req, http::status::forbidden,
                        "forbidden: this server answers to localhost");
  }
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    Response res = textResponse(req, http::status::method_not_allowed, "method not allowed");
    res.set(http::field::allow, "GET, HEAD");
    return res;
  }
  const PageAsset* asset = findPageAsset(req.target());
  if (!asset) return textResponse(req, http::status::not_found, "not found");
  Response res{http::status::ok, req.version()};
  res.set(http::field::server, "volcast");
  res.set(http::field::content_type, asset->contentType);
  res.set(http::field::cache_control, "no-cache");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("X-Frame-Options", "DENY");
  res.set("Referrer-Policy", "no-referrer");
  res.set("Content-Security-Policy", kContentSecurityPolicy);
  res.keep_alive(req.keep_alive());
  if (req.method() == http::verb::get) {
    res.body() = std::string(asset->body());
    res.prepare_payload();
  } else {
    res.content_length(asset->size);
  }
  return res;
}

class WebSocketSession : public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(tcp::socket&& socket, std::shared_ptr<Context> ctx)
      : ws_(std::move(socket)),
        ctx_(std::move(ctx)),
        limiter_(ctx_->options.limits.maxMessagesPerSecond, ctx_->options.limits.burstMessages) {}

  ~WebSocketSession() {
    if (clientId_) {
      ctx_->render->removeClient(clientId_);
      log(*ctx_, "client " + std::to_string(clientId_) + " left (" +
                     std::to_string(ctx_->webSockets.load() - 1) + " connected)");
    }
    --ctx_->webSockets;
  }

  void run(Request req) {
    beast::get_lowest_layer(ws_).expires_never();  // the websocket's own timeouts apply
    websocket::stream_base::timeout timeouts =
        websocket::stream_base::timeout::suggested(beast::role_type::server);
    timeouts.idle_timeout = std::chrono::seconds(60);
    timeouts.keep_alive_pings = true;  // a vanished peer is noticed within a minute
    ws_.set_option(timeouts);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "volcast"); }));
    ws_.read_message_max(ctx_->options.limits.maxMessageBytes);
    ws_.async_accept(req,
                     beast::bind_front_handler(&WebSocketSession::onAccept, shared_from_this()));
  }

 private:
  struct Outgoing {
    std::shared_ptr<const std::string> data;
    bool frame = false;  // binary frame (else JSON text)
  };

  void onAccept(beast::error_code ec) {
    if (ec) return;
    const std::weak_ptr<WebSocketSession> weak = weak_from_this();
    const auto executor = ws_.get_executor();
    // The render thread hands results over by posting to this session's strand; a session
    // that has gone by then simply drops them.
    clientId_ = ctx_->render->addClient(
        ctx_->initial,
        [weak, executor](std::shared_ptr<const std::string> frame) {
          net::post(executor, [weak, frame = std::move(frame)]() mutable {
            if (auto self = weak.lock()) self->send({std::move(frame), true});
          });
        },
        [weak, executor](std::string error) {
          net::post(executor, [weak, error = std::move(error)]() mutable {
            if (auto self = weak.lock()) self->sendText(std::move(error));
          });
        });
    log(*ctx_, "client " + std::to_string(clientId_) + " connected (" +
                   std::to_string(ctx_->webSockets.load()) + " connected)");
    sendText(ctx_->hello);
    doRead();
  }

  void doRead() {
    ws_.async_read(buffer_,
                   beast::bind_front_handler(&WebSocketSession::onRead, shared_from_this()));
  }

  void onRead(beast::error_code ec, std::size_t) {
    if (ec) return;  // closed, timed out, or too big (Beast has sent close code 1009)
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (closing_) return;
    if (!limiter_.admit()) {
      // Over the rate: the message is ignored, with a note at most once a second; a client
      // refused more than twice the burst within a second is flooding and is closed.
      const auto now = RateLimiter::Clock::now();
      if (now - refusedSince_ > std::chrono::seconds(1)) {
        refusedSince_ = now;
        refusedInWindow_ = 0;
      }
      if (++refusedInWindow_ > 2 * ctx_->options.limits.burstMessages) {
        return closeWith(websocket::close_code::policy_error, "message rate limit");
      }
      if (now - lastRateNote_ > std::chrono::seconds(1)) {
        lastRateNote_ = now;
        sendText(errorJson("message rate limit: at most " +
                           std::to_string(int(ctx_->options.limits.maxMessagesPerSecond)) +
                           " messages per second; messages were ignored"));
      }
      return doRead();
    }
    if (!ws_.got_text()) {
      sendText(errorJson("message: expected JSON text, found a binary message"));
      return doRead();
    }
    try {
      const ClientMessage m = parseClientMessage(text, ctx_->options.limits);
      ctx_->render->update(clientId_, m);
    } catch (const Error& e) {
      sendText(errorJson(e.what()));
    }
    doRead();
  }

  void sendText(std::string text) {
    // Notes to a client that does not read are bounded; frames are bounded by the render
    // service (one in flight).
    if (queuedText_ >= ctx_->options.limits.maxQueuedTextMessages) return;
    ++queuedText_;
    send({std::make_shared<const std::string>(std::move(text)), false});
  }

  void send(Outgoing out) {
    if (closing_) return;
    queue_.push_back(std::move(out));
    if (!writing_) doWrite();
  }

  void doWrite() {
    writing_ = true;
    const Outgoing& out = queue_.front();
    ws_.binary(out.frame);
    ws_.async_write(net::buffer(*out.data),
                    beast::bind_front_handler(&WebSocketSession::onWrite, shared_from_this()));
  }

  void onWrite(beast::error_code ec, std::size_t) {
    const Outgoing out = std::move(queue_.front());
    queue_.pop_front();
    if (!out.frame) --queuedText_;
    if (ec) {  // the peer is gone: drop what was queued
      writing_ = false;
      queue_.clear();
      queuedText_ = 0;
      return;
    }
    if (out.frame) ctx_->render->frameSent(clientId_);
    if (!queue_.empty()) return doWrite();
    writing_ = false;
    if (pendingClose_) startClose();
  }

  void closeWith(websocket::close_code code, const std::string& reason) {
    closing_ = true;
    pendingClose_ = websocket::close_reason(code, reason);
    if (!writing_) startClose();
  }

  void startClose() {
    const websocket::close_reason reason = *pendingClose_;
    pendingClose_.reset();
    writing_ = true;
    ws_.async_close(reason, [self = shared_from_this()](beast::error_code) {});
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::shared_ptr<Context> ctx_;
  uint64_t clientId_ = 0;
  RateLimiter limiter_;
  std::deque<Outgoing> queue_;
  bool writing_ = false, closing_ = false;
  int queuedText_ = 0;
  double refusedInWindow_ = 0;  // refusals since refusedSince_ (a window of one second)
  RateLimiter::Clock::time_point refusedSince_{}, lastRateNote_{};
  std::optional<websocket::close_reason> pendingClose_;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, std::shared_ptr<Context> ctx)
      : stream_(std::move(socket)), ctx_(std::move(ctx)) {
    ++ctx_->httpConnections;
  }
  ~HttpSession() { --ctx_->httpConnections; }

  void run() {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&HttpSession::doRead, shared_from_this()));
  }

 private:
  void doRead() {
    parser_.emplace();
    parser_->header_limit(std::uint32_t(ctx_->options.limits.maxHttpHeaderBytes));
    parser_->body_limit(4096);
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::onRead, shared_from_this()));
  }

  void onRead(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
        ec == net::error::operation_aborted || ec == net::error::connection_reset) {
      return shutdown();
    }
    if (ec) {
      // Malformed or oversized: answer once and close.
      Request bare;
      bare.version(11);
      const auto status = ec == http::error::header_limit
                              ? http::status::request_header_fields_too_large
                          : ec == http::error::body_limit ? http::status::payload_too_large
                                                          : http::status::bad_request;
      Response res = textResponse(bare, status, "bad request: " + ec.message());
      res.keep_alive(false);
      return write(std::move(res));
    }
    Request req = parser_->release();
    if (websocket::is_upgrade(req)) return upgrade(std::move(req));
    write(answer(req, *ctx_));
  }

  void upgrade(Request req) {
    const std::string host(req[http::field::host]);
    const std::string origin(req[http::field::origin]);
    if (ctx_->loopbackOnly && !isLoopbackName(hostName(host))) {
      return write(textResponse(req, http::status::forbidden, "forbidden: foreign Host"));
    }
    // A browser always sends Origin; it must be this server's own page.
    if (!origin.empty() && origin != "http://" + host) {
      return write(textResponse(req, http::status::forbidden, "forbidden: foreign Origin"));
    }
    if (req.target() != "/ws")
      return write(textResponse(req, http::status::not_found, "not found"));
    if (ctx_->webSockets.load() >= ctx_->options.limits.maxClients) {
      return write(textResponse(
          req, http::status::service_unavailable,
          "busy: " + std::to_string(ctx_->options.limits.maxClients) + " viewers are connected"));
    }
    ++ctx_->webSockets;
    std::make_shared<WebSocketSession>(stream_.release_socket(), ctx_)->run(std::move(req));
  }

  void write(Response res) {
    response_ = std::move(res);
    http::async_write(stream_, *response_,
                      beast::bind_front_handler(&HttpSession::onWrite, shared_from_this()));
  }

  void onWrite(beast::error_code ec, std::size_t) {
    const bool keepAlive = response_ && response_->keep_alive();
    response_.reset();
    if (ec || !keepAlive) return shutdown();
    doRead();
  }

  void shutdown() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_{16 * 1024};  // caps what a request may buffer
  std::shared_ptr<Context> ctx_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<Response> response_;
};

net::ip::address parseHost(const std::string& host) {
  if (host == "localhost") return net::ip::make_address("127.0.0.1");
  beast::error_code ec;
  const auto address = net::ip::make_address(host, ec);
  if (ec) {
    throw Error(ErrorKind::Usage,
                "--host: expected an IP address (or localhost), found '" + host + "'");
  }
  return address;
}

}  // namespace

struct Server::Impl {
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::optional<net::signal_set> signals;
  std::shared_ptr<Context> ctx = std::make_shared<Context>();
  uint16_t port = 0;

  void doAccept() {
    acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
      if (ec == net::error::operation_aborted) return;
      if (!ec) {
        if (ctx->httpConnections.load() >= ctx->options.maxHttpConnections) {
          beast::error_code ignored;
          socket.close(ignored);  // over the connection limit: refuse at once
        } else {
          std::make_shared<HttpSession>(std::move(socket), ctx)->run();
        }
      }
      doAccept();
    });
  }

  ~Impl() {
    // The render thread posts to sessions' strands, and its clients hold those strands: stop
    // it and drop them before the io_context goes.
    if (ctx->render) {
      ctx->render->stop();
      ctx->render->removeAllClients();
    }
  }
};

Server::Server(ServerOptions options, std::shared_ptr<RenderService> render, ViewState initial)
    : impl_(std::make_unique<Impl>()) {
  Context& ctx = *impl_->ctx;
  const net::ip::address address = parseHost(options.host);
  ctx.loopbackOnly = address.is_loopback();
  ctx.options = std::move(options);
  ctx.render = std::move(render);
  ctx.initial = std::move(initial);
  const Histogram histogram = computeHistogram(ctx.render->volume(), 256);
  HelloInfo hello;
  hello.volume = &ctx.render->volume();
  hello.volumeName = ctx.options.volumeName;
  hello.histogram = &histogram;
  hello.state = &ctx.initial;
  hello.backend = ctx.render->backendName();
  hello.device = ctx.render->deviceName();
  hello.limits = ctx.options.limits;
  ctx.hello = helloJson(hello);

  const tcp::endpoint endpoint{address, ctx.options.port};
  beast::error_code ec;
  auto& acceptor = impl_->acceptor;
  acceptor.open(endpoint.protocol(), ec);
  if (!ec) acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) {
    throw Error(ErrorKind::Runtime, "serve: cannot listen on " + ctx.options.host + ":" +
                                        std::to_string(ctx.options.port) + ": " + ec.message());
  }
  impl_->port = acceptor.local_endpoint().port();
  if (ctx.options.handleSignals) {
    impl_->signals.emplace(impl_->ioc, SIGINT, SIGTERM);
    impl_->signals->async_wait([this](beast::error_code e, int) {
      if (!e) stop();
    });
  }
  impl_->doAccept();
}

Server::~Server() = default;

uint16_t Server::port() const {
  return impl_->port;
}

std::string Server::url() const {
  const auto address = impl_->acceptor.local_endpoint().address();
  const std::string host = address.is_v6() ? "[" + address.to_string() + "]" : address.to_string();
  return "http://" + host + ":" + std::to_string(impl_->port) + "/";
}

void Server::run() {
  impl_->ioc.run();
}

void Server::stop() {
  impl_->ioc.stop();
}

}  // namespace volcast::web
