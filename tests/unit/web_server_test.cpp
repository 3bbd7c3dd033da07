// The HTTP + WebSocket server in-process on a free loopback port, spoken to over real sockets:
// it serves only its page, refuses foreign hosts and origins, bad and oversized messages,
// floods and one client too many, and goes on serving others after each.
#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>
#include <thread>

#include "server/http_server.h"
#include "volcast_testing/procedural.h"

namespace volcast::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

class RunningServer {
 public:
  explicit RunningServer(Limits limits = {}) {
    auto volume = std::make_shared<Volume>(testing::sheppLogan(16));
    render_ =
        std::make_shared<RenderService>(volume, Renderer::create(Backend::Cpu), RenderSettings{});
    ServerOptions options;
    options.port = 0;
    options.limits = limits;
    options.log = false;
    options.handleSignals = false;
    ViewState initial;
    initial.width = initial.height = 24;
    server_ = std::make_unique<Server>(options, render_, initial);
    thread_ = std::thread([this] { server_->run(); });
  }
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  uint16_t port() const { return server_->port(); }
  std::string host() const { return "127.0.0.1:" + std::to_string(port()); }
  RenderService& render() { return *render_; }

 private:
  std::shared_ptr<RenderService> render_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
};

// Runs one asynchronous operation on ioc and gives up (throws) after a few seconds, so a server
// that never answers fails the test instead of hanging it.
template <class Start>
void await(net::io_context& ioc, tcp::socket& socket, beast::error_code& ec, Start start) {
  bool done = false;
  ioc.restart();
  start([&](beast::error_code e, auto&&...) {
    ec = e;
    done = true;
  });
  ioc.run_for(std::chrono::seconds(10));
  if (!done) {
    beast::error_code ignored;
    socket.cancel(ignored);
    ioc.restart();
    ioc.run();
    throw std::runtime_error("timed out waiting for the server");
  }
}

tcp::socket connectTo(net::io_context& ioc, uint16_t port) {
  tcp::socket s(ioc);
  s.connect({net::ip::make_address("127.0.0.1"), port});
  return s;
}

struct HttpReply {
  int status = 0;
  std::string body, contentType;
};

HttpReply request(uint16_t port, http::verb method, const std::string& target,
                  const std::string& host) {
  net::io_context ioc;
  tcp::socket s = connectTo(ioc, port);
  http::request<http::empty_body> req{method, target, 11};
  req.set(http::field::host, host);
  req.keep_alive(false);
  http::write(s, req);
  beast::flat_buffer b;
  http::response_parser<http::string_body> parser;
  parser.skip(method == http::verb::head);  // a HEAD answer has a length but no body
  beast::error_code ec;
  await(ioc, s, ec, [&](auto handler) { http::async_read(s, b, parser, std::move(handler)); });
  if (ec) throw beast::system_error(ec);
  const auto& res = parser.get();
  return {int(res.result_int()), res.body(), std::string(res[http::field::content_type])};
}

// Raw bytes in, the first line of the answer out (for requests no client library would send).
std::string rawRequest(uint16_t port, const std::string& bytes) {
  net::io_context ioc;
  tcp::socket s = connectTo(ioc, port);
  beast::error_code ec;
  net::write(s, net::buffer(bytes), ec);  // the server may answer and close before the end
  std::string out(512, '\0');
  size_t n = 0;
  await(ioc, s, ec, [&](auto handler) {
    s.async_read_some(net::buffer(out),
                      [&n, handler = std::move(handler)](beast::error_code e, size_t got) mutable {
                        n = got;
                        handler(e);
                      });
  });
  out.resize(n);
  return out.substr(0, out.find("\r\n"));
}

class WsClient {
 public:
  explicit WsClient(const RunningServer& server, const std::string& origin = "")
      : ws_(connectTo(ioc_, server.port())) {
    if (!origin.empty()) {
      ws_.set_option(websocket::stream_base::decorator(
          [origin](websocket::request_type& r) { r.set(http::field::origin, origin); }));
    }
    ws_.read_message_max(64 << 20);
    beast::error_code ec;
    await(ioc_, ws_.next_layer(), ec,
          [&](auto handler) { ws_.async_handshake(server.host(), "/ws", std::move(handler)); });
    if (ec) throw beast::system_error(ec);
  }
  void sendText(const std::string& s) {
    ws_.text(true);
    ws_.write(net::buffer(s));
  }
  void sendBinary(const std::string& s) {
    ws_.binary(true);
    ws_.write(net::buffer(s));
  }
  // One message into b; the error (closed, ...) when there is none.
  beast::error_code read(beast::flat_buffer& b) {
    beast::error_code ec;
    await(ioc_, ws_.next_layer(), ec, [&](auto handler) { ws_.async_read(b, std::move(handler)); });
    return ec;
  }
  // The next message: {true, text} or {false, frame header JSON}.
  std::pair<bool, std::string> next() {
    beast::flat_buffer b;
    if (const auto ec = read(b)) throw beast::system_error(ec);
    const std::string m = beast::buffers_to_string(b.data());
    if (ws_.got_text()) return {true, m};
    return {false, unpackFrame(m).header};
  }
  json nextText() {
    for (;;) {
      auto [text, m] = next();
      if (text) return json::parse(m);
    }
  }
  json nextFrame() {
    for (;;) {
      auto [text, m] = next();
      if (!text) return json::parse(m);
    }
  }
  // Sends an update with seq and waits for a frame rendered for it: the session still answers.
  json frameForUpdate(int seq) {
    sendText(R"({"type":"update","seq":)" + std::to_string(seq) + "}");
    return frameFor(seq);
  }
  // Skips frames up to one for update seq (the final one, at rest, when asked).
  json frameFor(int seq, bool final = false) {
    json f = nextFrame();
    while (f["inputSeq"] != seq || (final && !f["final"].get<bool>()))
      f = nextFrame();
    return f;
  }
  websocket::stream<tcp::socket>& ws() { return ws_; }

 private:
  net::io_context ioc_;
  websocket::stream<tcp::socket> ws_;
};

TEST(WebServer, ServesOnlyItsOwnPage) {
  RunningServer server;
  const std::string host = server.host();
  const HttpReply index = request(server.port(), http::verb::get, "/", host);
  EXPECT_EQ(index.status, 200);
  EXPECT_NE(index.body.find("volcast"), std::string::npos);
  EXPECT_EQ(index.contentType, "text/html; charset=utf-8");
  const HttpReply js = request(server.port(), http::verb::get, "/js/main.js?v=1", host);
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.contentType, "text/javascript; charset=utf-8");
  EXPECT_EQ(request(server.port(), http::verb::head, "/style.css", host).status, 200);
  for (const char* target : {"/nope", "/../CMakeLists.txt", "/%2e%2e/%2e%2e/etc/passwd",
                             "//etc/passwd", "/js/../index.html", "/index.html/", "/ws"}) {
    EXPECT_EQ(request(server.port(), http::verb::get, target, host).status, 404) << target;
  }
  EXPECT_EQ(request(server.port(), http::verb::post, "/", host).status, 405);
  EXPECT_EQ(request(server.port(), http::verb::delete_, "/index.html", host).status, 405);
  // A loopback server answers only to loopback names (DNS rebinding).
  EXPECT_EQ(request(server.port(), http::verb::get, "/", "evil.example:80").status, 403);
  EXPECT_EQ(
      request(server.port(), http::verb::get, "/", "localhost:" + std::to_string(server.port()))
          .status,
      200);
}

TEST(WebServer, RefusesMalformedAndOversizedHttp) {
  RunningServer server;
  EXPECT_EQ(rawRequest(server.port(), "NONSENSE\r\n\r\n"), "HTTP/1.1 400 Bad Request");
  const std::string bigHeader =
      "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Junk: " + std::string(20000, 'a') + "\r\n\r\n";
  EXPECT_EQ(rawRequest(server.port(), bigHeader).substr(0, 12), "HTTP/1.1 431");
  EXPECT_EQ(request(server.port(), http::verb::get, "/", server.host()).status, 200)
      << "the server stopped answering";
}

TEST(WebServer, HelloThenFramesForEachClientsOwnView) {
  RunningServer server;
  WsClient a(server, "http://" + server.host()), b(server);
  const json hello = a.nextText();
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["volume"]["dims"], json({16, 16, 16}));
  EXPECT_EQ(hello["histogram"]["counts"].size(), 256u);
  EXPECT_EQ(hello["state"]["size"], json({24, 24}));
  a.sendText(R"({"type":"update","seq":5,"size":[32,16],"camera":{"azimuth":80}})");
  b.sendText(R"({"type":"update","seq":9,"size":[20,20]})");
  const json fa = a.frameFor(5, true);
  EXPECT_EQ(fa["width"], 32);
  EXPECT_EQ(fa["height"], 16);
  EXPECT_EQ(fa["format"], "png");
  const json fb = b.frameFor(9, true);
  EXPECT_EQ(fb["width"], 20);
}

TEST(WebServer, BadMessagesGetAnErrorAndTheSessionGoesOn) {
  RunningServer server;
  WsClient c(server);
  EXPECT_EQ(c.nextText()["type"], "hello");
  for (const char* bad : {"{", "[]", R"({"type":"update","camera":{"elevation":500}})",
                          R"({"type":"update","size":[100000,100000]})"}) {
    c.sendText(bad);
    const json e = c.nextText();
    EXPECT_EQ(e["type"], "error") << bad;
  }
  c.sendBinary("\x01\x02\x03");
  EXPECT_NE(c.nextText()["message"].get<std::string>().find("binary"), std::string::npos);
  c.frameForUpdate(77);
}

// Issue 18: nesting deep enough to overflow a recursive parser's stack, within the size limit.
TEST(WebServer, DeeplyNestedMessagesGetAnErrorAndTheSessionGoesOn) {
  RunningServer server;
  WsClient c(server);
  EXPECT_EQ(c.nextText()["type"], "hello");
  const std::string deep(60000, '['), balanced = std::string(30000, '[') + std::string(30000, ']');
  for (const std::string& bad : {deep, R"({"type":"update","tf":)" + deep,
                                 R"({"type":"update","tf":{"points":)" + balanced + "}}"}) {
    c.sendText(bad);
    const json e = c.nextText();
    EXPECT_EQ(e["type"], "error");
    EXPECT_NE(e["message"].get<std::string>().find("nesting"), std::string::npos) << e.dump();
  }
  c.frameForUpdate(78);
}

TEST(WebServer, OversizedMessageClosesOnlyThatClient) {
  Limits limits;
  limits.maxMessageBytes = 4096;
  RunningServer server(limits);
  WsClient big(server), other(server);
  EXPECT_EQ(big.nextText()["type"], "hello");
  EXPECT_EQ(other.nextText()["type"], "hello");
  big.sendText(std::string(5000, ' '));
  beast::error_code ec;
  for (int i = 0; i < 100 && !ec; ++i) {
    beast::flat_buffer b;
    ec = big.read(b);
  }
  EXPECT_EQ(ec, websocket::error::closed);
  EXPECT_EQ(big.ws().reason().code, websocket::close_code::too_big);
  // Text that is not UTF-8 breaks the protocol: that client is closed (1007), no other.
  WsClient garbled(server);
  EXPECT_EQ(garbled.nextText()["type"], "hello");
  garbled.sendText("\xff\xfe{}");
  ec = {};
  for (int i = 0; i < 100 && !ec; ++i) {
    beast::flat_buffer b;
    ec = garbled.read(b);
  }
  EXPECT_EQ(garbled.ws().reason().code, websocket::close_code::bad_payload);
  other.frameForUpdate(3);
}

TEST(WebServer, FloodIsRateLimitedThenClosed) {
  Limits limits;
  limits.maxMessagesPerSecond = 20;
  limits.burstMessages = 10;
  RunningServer server(limits);
  WsClient c(server);
  EXPECT_EQ(c.nextText()["type"], "hello");
  // Over twice the burst refused within a second closes the session; the first refusal
  // brings a note.
  for (int i = 0; i < 200; ++i)
    c.sendText(R"({"type":"update"})");
  bool noted = false;
  beast::error_code ec;
  while (!ec) {
    beast::flat_buffer b;
    ec = c.read(b);
    if (!ec && c.ws().got_text()) {
      noted = noted || beast::buffers_to_string(b.data()).find("rate limit") != std::string::npos;
    }
  }
  EXPECT_TRUE(noted);
  EXPECT_EQ(ec, websocket::error::closed);
  EXPECT_EQ(c.ws().reason().code, websocket::close_code::policy_error);
  WsClient after(server);
  EXPECT_EQ(after.nextText()["type"], "hello");
}

TEST(WebServer, RefusesForeignOriginsOtherPathsAndOneClientTooMany) {
  Limits limits;
  limits.maxClients = 2;
  RunningServer server(limits);
  EXPECT_THROW(WsClient(server, "http://evil.example"), beast::system_error);
  {
    net::io_context ioc;
    websocket::stream<tcp::socket> ws(connectTo(ioc, server.port()));
    beast::error_code ec;
    await(ioc, ws.next_layer(), ec, [&](auto handler) {
      ws.async_handshake(server.host(), "/elsewhere", std::move(handler));
    });
    EXPECT_EQ(ec, websocket::error::upgrade_declined);
  }
  {
    WsClient one(server), two(server);
    EXPECT_EQ(one.nextText()["type"], "hello");
    EXPECT_EQ(two.nextText()["type"], "hello");
    EXPECT_THROW(WsClient three(server), beast::system_error);
  }
  // Both left: room again (the count drops once their sessions have gone).
  for (int i = 0; i < 100 && server.render().stats().clients > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  WsClient again(server);
  EXPECT_EQ(again.nextText()["type"], "hello");
}

TEST(WebServer, ClientsVanishingMidFrameHarmNothing) {
  RunningServer server;
  for (int i = 0; i < 30; ++i) {
    WsClient c(server);
    c.sendText(R"({"type":"update","seq":1,"size":[200,200],"camera":{"azimuth":)" +
               std::to_string(i * 11) + "}}");
    if (i % 3 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(i));
    // Drop the TCP connection without a close handshake.
    beast::error_code ec;
    c.ws().next_layer().close(ec);
  }
  for (int i = 0; i < 200 && server.render().stats().clients > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(server.render().stats().clients, 0u) << "sessions of vanished clients linger";
  WsClient c(server);
  c.frameForUpdate(4);
}

}  // namespace
}  // namespace volcast::web
