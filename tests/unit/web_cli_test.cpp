// `volcast serve` from the command line: bad arguments exit 1, a missing file 2, a port in use
// 3 (each naming the problem), and SIGTERM stops a running server with exit code 0.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <boost/asio/ip/tcp.hpp>
#include <cstdio>
#include <string>

#include "test_support.h"

namespace volcast::web {
namespace {

using RunResult = volcast::testing::CommandResult;

RunResult run(const std::string& commandLine) {
  return volcast::testing::runCommand(commandLine);
}

RunResult serve(const std::string& args) {
  return run(std::string(VOLCAST_CLI_PATH) + " serve --demo-size 8 " + args);
}

TEST(WebCli, BadArgumentsAndFilesAreRefusedByName) {
  const RunResult host = serve("--host not-an-address --port 0");
  EXPECT_EQ(host.exitCode, 1) << host.output;
  EXPECT_NE(host.output.find("--host"), std::string::npos) << host.output;
  EXPECT_NE(host.output.find("not-an-address"), std::string::npos) << host.output;
  EXPECT_EQ(serve("--port 70000").exitCode, 1);
  const RunResult tf = serve("--tf no-such-preset --port 0");
  EXPECT_EQ(tf.exitCode, 1) << tf.output;
  const RunResult file = serve("/nonexistent/volume.raw --dims 2,2,2 --type u8 --port 0");
  EXPECT_EQ(file.exitCode, 2) << file.output;
  EXPECT_NE(file.output.find("/nonexistent/volume.raw"), std::string::npos) << file.output;
}

TEST(WebCli, APortInUseIsARuntimeError) {
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::acceptor taken(
      ioc, {boost::asio::ip::make_address("127.0.0.1"), 0});  // bound and listening
  const std::string port = std::to_string(taken.local_endpoint().port());
  const RunResult r = serve("--port " + port);
  EXPECT_EQ(r.exitCode, 3) << r.output;
  EXPECT_NE(r.output.find("cannot listen on 127.0.0.1:" + port), std::string::npos) << r.output;
}

TEST(WebCli, SigtermStopsTheServerCleanly) {
  const RunResult r = run("timeout --preserve-status -s TERM 2 " + std::string(VOLCAST_CLI_PATH) +
                          " serve --demo-size 8 --port 0");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("volcast serve: http://127.0.0.1:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("volcast serve: stopped"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace volcast::web
