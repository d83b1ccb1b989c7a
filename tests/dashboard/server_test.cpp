// The dashboard's web server against a client of its own (cpp-httplib): what it takes commands
// from, one listener per port, the recording as a download.
#include <gtest/gtest.h>
#include <unistd.h>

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

}  // namespace
}  // namespace lazo
