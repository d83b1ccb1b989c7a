#pragma once
/// The dashboard's web server (cpp-httplib), on a loopback address only:
///   GET  /                 the page (host/dashboard/page.html, built into lazo)
///   GET  /chart.js         Chart.js from Debian's libjs-chart.js
///   GET  /api/events       Server-Sent Events: "hello" (the snapshot), then sample, reply,
///                          board, command, edge, status, reject (host/dashboard/session.hpp)
///   GET  /api/state        the snapshot as JSON
///   GET  /api/csv          the recording (t, r, y, u, ...) as last written, as a download
///   POST /api/command      {"line": "k 2.0 0.9594"} -> {"id": 3}; 400 {"error": "..."} for a
///                          line that is no command, 409 when none can be sent now (no board,
///                          busy)
/// Commands are taken only with a Host header naming the loopback address, no foreign Origin and
/// a JSON body (no other web page can drive the board through a browser); at most 16 event
/// streams (pages) at once.
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "host/dashboard/session.hpp"

namespace httplib {
class Server;
}

namespace lazo {
namespace dashboard {

/// "127.0.0.1:8080", "localhost:8080" or "8080"; port 0: any free port. Throws
/// std::invalid_argument for anything else (the dashboard serves the loopback address only).
struct ListenAddress {
  std::string host = "127.0.0.1";
  int port = 8080;
  static ListenAddress parse(const std::string& text);
};

/// Where Debian's libjs-chart.js puts the UMD build; throws std::runtime_error saying how to
/// install it when it is not there.
std::string chartJsPath();

/// The page's HTML (generated from host/dashboard/page.html).
extern const char* const kPageHtml;

class WebServer {
 public:
  /// Binds the address (throws std::runtime_error when it cannot).
  WebServer(Session& session, const ListenAddress& address);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const { return port_; }
  std::string url() const;
  /// Serves in a thread of its own.
  void start();
  /// Stops serving; event streams end once the session has stopped.
  void stop();

 private:
  // The constructor's parts: the checks every request passes before routing, the routes in
  // groups, the address bound (throws std::runtime_error when it cannot be).
  void addRequestChecks();
  void addPageRoutes();
  void addEventRoute();
  void addCommandRoute();
  void bindAddress(const ListenAddress& address);

  Session& session_;
  std::unique_ptr<httplib::Server> server_;
  std::string host_, chartJs_;
  int port_ = 0;
  std::atomic<int> streams_{0};  // open /api/events streams
  std::thread thread_;
};

}  // namespace dashboard
}  // namespace lazo
