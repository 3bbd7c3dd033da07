// `volcast serve` from the command line: bad arguments exit 1, a missing file 2, a port in use
// 3 (each naming the problem), and SIGTERM stops a running server with exit code 0.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <csignal>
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

// The server is started directly (no shell or `timeout` in between, which would take the signal
// themselves) and signalled only once it says it listens: a slow start under load cannot race it.
TEST(WebCli, SigtermStopsTheServerCleanly) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    execl(VOLCAST_CLI_PATH, VOLCAST_CLI_PATH, "serve", "--demo-size", "8", "--port", "0",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  std::string output;
  bool listening = false, signalled = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (;;) {
    pollfd p{fds[0], POLLIN, 0};
    if (poll(&p, 1, 100) > 0) {
      char buf[4096];
      const ssize_t n = read(fds[0], buf, sizeof buf);
      if (n <= 0) break;  // the server closed its output: it has exited
      output.append(buf, size_t(n));
    }
    listening = output.find("volcast serve: http://127.0.0.1:") != std::string::npos;
    if (listening && !signalled) {
      kill(pid, SIGTERM);
      signalled = true;
    }
    if (!signalled && std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      signalled = true;
    }
  }
  close(fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(listening) << output;
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status) << "\n" << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_NE(output.find("volcast serve: stopped"), std::string::npos) << output;
}

}  // namespace
}  // namespace volcast::web
