// The dashboard's web server against a client of its own (cpp-httplib): what it takes commands
// from, one listener per port, the recording as a download.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include <filesystem>
#include <fstream>
#include <string>

#include "host/dashboard/server.hpp"
#include "host/dashboard/session.hpp"

// After Eigen (through the session): httplib's <resolv.h> defines _res, an Eigen parameter name.
#include <httplib.h>

namespace lazo {
namespace {

std::string scratchCsv() {
  const auto dir = std::filesystem::temp_directory_path() / "lazo_dashboard_server_test";
  std::filesystem::create_directories(dir);
  // One file per test and process: ctest runs them side by side.
  const auto path =
      dir / (std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
             std::to_string(::getpid()) + ".csv");
  std::filesystem::remove(path);
  return path.string();
}

struct Served {
  Served() : session(config()), server(session, dashboard::ListenAddress::parse("127.0.0.1:0")) {
    session.connected("test");
    server.start();
  }
  ~Served() {
    session.finish();
    server.stop();
  }
  static dashboard::SessionConfig config() {
    dashboard::SessionConfig c;
    c.csvPath = scratchCsv();
    return c;
  }
  int post(const std::string& body, const std::string& type, const httplib::Headers& headers = {}) {
    httplib::Client client("127.0.0.1", server.port());
    const auto res = client.Post("/api/command", headers, body, type.c_str());
    return res ? res->status : -1;
  }
  dashboard::Session session;
  dashboard::WebServer server;
};

// Its own page's request is taken; another site's page (an Origin of its own, or a body of a
// type a page may send elsewhere without asking: text/plain) and another Host are refused.
TEST(DashboardServer, TakesCommandsFromItsOwnPageOnly) {
  Served s;
  const std::string line = R"({"line": "auto"})";
  EXPECT_EQ(s.post(line, "application/json"), 200);
  EXPECT_EQ(s.post(line, "application/json", {{"Origin", s.server.url()}}), 200);
  EXPECT_EQ(s.post(line, "application/json", {{"Origin", "http://evil.example"}}), 403);
  EXPECT_EQ(s.post(line, "application/json", {{"Origin", "null"}}), 403);
  EXPECT_EQ(s.post(line, "text/plain"), 415);
  EXPECT_EQ(s.post(line, "Application/JSON; charset=utf-8"), 200);  // media types ignore case
  EXPECT_EQ(s.post(line, "application/json", {{"Host", "evil.example"}}), 403);
  EXPECT_EQ(s.post("not json", "application/json"), 400);
  EXPECT_EQ(s.post(R"({"line": "   "})", "application/json"), 400);  // no command
  for (int i = 0; i < 9; ++i) s.post(R"({"line": "auto"})", "application/json");
  EXPECT_EQ(s.post(line, "application/json"), 409);  // a good line, but 8 wait already
}

// A second dashboard on a port in use is refused (httplib's SO_REUSEPORT let both listen and
// share the requests).
TEST(DashboardServer, OneDashboardAPort) {
  Served s;
  dashboard::Session other(Served::config());
  EXPECT_THROW(dashboard::WebServer(other, dashboard::ListenAddress::parse(
                                               "127.0.0.1:" + std::to_string(s.server.port()))),
               std::runtime_error);
}

// The recording as last written, as a download: none before the first write, then the CSV.
TEST(DashboardServer, TheRecordingDownloads) {
  Served s;
  httplib::Client client("127.0.0.1", s.server.port());
  auto res = client.Get("/api/csv");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  s.session.feed('r', 0.1);
  for (char c : std::string(":3.50\ty:0.00\tu:5.00\n")) s.session.feed(c, 0.1);
  s.session.writeCsv();
  res = client.Get("/api/csv");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->body.rfind("t,r,y,u", 0), 0u) << res->body;
  EXPECT_NE(res->get_header_value("Content-Disposition").find("TheRecordingDownloads-"),
            std::string::npos);
}

// ---- hostile clients, on loopback only, each bounded in count and time ----------------------

// A raw connection to the server: what a hostile client sends, byte by byte if it likes.
class RawClient {
 public:
  explicit RawClient(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
    timeval tv{5, 0};
    if (fd_ >= 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~RawClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;
  bool open() const { return fd_ >= 0; }
  bool send(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == ssize_t(bytes.size());
  }
  /// The status of the response's first line, -1 without one.
  int status() {
    std::string got;
    char buf[512];
    ssize_t n;
    while (got.find("\r\n") == std::string::npos && (n = ::recv(fd_, buf, sizeof buf, 0)) > 0) {
      got.append(buf, size_t(n));
    }
    int code = -1;
    return std::sscanf(got.c_str(), "HTTP/1.1 %d", &code) == 1 ? code : -1;
  }

 private:
  int fd_ = -1;
};

std::string host(const Served& s) {
  return "127.0.0.1:" + std::to_string(s.server.port());
}

// A body larger than a command is refused before it is read (six parallel 800-MB bodies
// aborted the dashboard: no payload limit).
TEST(DashboardServer, ABodyLargerThanACommandIs413) {
  Served s;
  RawClient c(s.server.port());
  ASSERT_TRUE(c.open());
  ASSERT_TRUE(c.send("POST /api/command HTTP/1.1\r\nHost: " + host(s) +
                     "\r\nContent-Type: application/json\r\nContent-Length: 52428800\r\n\r\n" +
                     std::string(65536, ' ')));
  EXPECT_EQ(c.status(), 413);
}

// Two Host or two Origin headers, one of them good, are refused (one such request reached the
// board); every route answers only requests addressed to it (a DNS-rebinding page names its own
// host: it could read the telemetry, the settings and the recording).
TEST(DashboardServer, DuplicateOrForeignHostsAreRefusedOnEveryRoute) {
  Served s;
  const std::string good = "Host: " + host(s) + "\r\n";
  const std::string body = R"({"line": "ref 4.27"})";
  const auto post = [&](const std::string& headers) {
    RawClient c(s.server.port());
    c.send("POST /api/command HTTP/1.1\r\n" + headers +
           "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
           "\r\n\r\n" + body);
    return c.status();
  };
  EXPECT_EQ(post(good + "Host: evil.example\r\n"), 400);
  EXPECT_EQ(post("Host: evil.example\r\n" + good), 400);
  EXPECT_EQ(post(good + "Origin: http://" + host(s) + "\r\nOrigin: http://evil.example\r\n"), 400);
  uint64_t cursor = 0;
  EXPECT_EQ(s.session.snapshot(cursor).find("4.27"), std::string::npos) << "a command got through";
  for (const char* route : {"/", "/chart.js", "/api/state", "/api/csv", "/api/events"}) {
    RawClient c(s.server.port());
    c.send(std::string("GET ") + route +
           " HTTP/1.1\r\nHost: rebind.example:" + std::to_string(s.server.port()) + "\r\n\r\n");
    EXPECT_EQ(c.status(), 403) << route;
    RawClient ok(s.server.port());
    ok.send(std::string("GET ") + route + " HTTP/1.1\r\n" + good + "\r\n");
    EXPECT_NE(ok.status(), 403) << route;
  }
}

// GET / as the page does, with its wall time; -1 when it failed.
double pageLoadSeconds(const Served& s) {
  httplib::Client client("127.0.0.1", s.server.port());
  client.set_connection_timeout(5);
  client.set_read_timeout(5);
  const auto start = std::chrono::steady_clock::now();
  const auto res = client.Get("/");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res && res->status == 200 ? seconds : -1;
}

// Held sockets cannot stall the page: 300 idle connections, then 40 clients sending their
// request a byte every 100 ms; the page loads in under a second each time (it timed out).
TEST(DashboardServer, HeldAndTricklingSocketsDoNotStallThePage) {
  Served s;
  {
    std::vector<std::unique_ptr<RawClient>> idle;
    for (int i = 0; i < 300; ++i) idle.push_back(std::make_unique<RawClient>(s.server.port()));
    ::usleep(100000);
    const double t = pageLoadSeconds(s);
    EXPECT_GT(t, 0);
    EXPECT_LT(t, 1.0) << "with 300 idle sockets";
  }
  std::atomic<bool> stop{false};
  std::vector<std::thread> trickle;
  const std::string request = "GET /api/state HTTP/1.1\r\nHost: " + host(s) + "\r\n\r\n";
  for (int i = 0; i < 40; ++i) {
    trickle.emplace_back([&s, &stop, request] {
      RawClient c(s.server.port());
      for (size_t k = 0; k < request.size() && !stop; ++k) {
        c.send(request.substr(k, 1));
        ::usleep(100000);
      }
    });
  }
  ::usleep(300000);
  const double t = pageLoadSeconds(s);
  stop = true;
  for (auto& th : trickle) th.join();
  EXPECT_GT(t, 0);
  EXPECT_LT(t, 1.0) << "with 40 byte-by-byte clients";
  RecordProperty("page_load_ms_trickling", int(t * 1000));
}

}  // namespace
}  // namespace lazo
