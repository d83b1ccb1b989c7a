#include "host/dashboard/server.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <sys/socket.h>

#include <atomic>
#include <cctype>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace lazo {
namespace dashboard {

namespace {

constexpr auto kEventWait = std::chrono::milliseconds(250);
constexpr int kKeepAliveEvery = 40;  // empty waits (10 s) between SSE comments
// Each open page holds a worker for its event stream: the pool has room for the streams allowed
// and for the page's other requests beside them.
constexpr int kMaxEventStreams = 16;
// Connections served at once: the streams, the page's other requests, and room beside them for
// clients that hold a connection without finishing a request (each idle one lets go after
// kReadTimeout; a trickling one holds its worker, but cannot take them all).
constexpr size_t kWorkers = 64;
// A command is a short JSON line; nothing the page sends is larger.
constexpr size_t kMaxBodyBytes = 4096;
// The page's requests arrive whole at once: a connection that sends nothing for this long, or
// waits this long for its next request, is closed.
constexpr time_t kReadTimeoutMs = 500;
constexpr time_t kKeepAliveSeconds = 2;

// httplib's ThreadPool serves the oldest connection first: 300 idle sockets held ahead of the
// page kept it waiting for all of them. Newest first, the page waits for one worker at most,
// which an idle socket frees within the read timeout.
class NewestFirstPool : public httplib::TaskQueue {
 public:
  explicit NewestFirstPool(size_t n) {
    for (size_t i = 0; i < n; ++i) threads_.emplace_back([this] { work(); });
  }
  ~NewestFirstPool() override = default;
  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      jobs_.push_back(std::move(fn));
    }
    cond_.notify_one();
  }
  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      shutdown_ = true;
    }
    cond_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cond_.wait(lock, [this] { return !jobs_.empty() || shutdown_; });
        if (shutdown_ && jobs_.empty()) return;
        fn = std::move(jobs_.back());
        jobs_.pop_back();
      }
      fn();
    }
  }
  std::vector<std::thread> threads_;
  std::deque<std::function<void()>> jobs_;
  bool shutdown_ = false;
  std::condition_variable cond_;
  std::mutex mutex_;
};

void sendJson(httplib::Response& res, int status, const nlohmann::json& j) {
  res.status = status;
  res.set_content(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  "application/json");
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

ListenAddress ListenAddress::parse(const std::string& text) {
  ListenAddress a;
  std::string port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    a.host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (a.host == "localhost") a.host = "127.0.0.1";
  const auto bad = [&text](const std::string& why) {
    return std::invalid_argument("--listen " + text + ": " + why +
                                 " (give 127.0.0.1:PORT, localhost:PORT or PORT)");
  };
  if (a.host != "127.0.0.1") {
    throw bad("the dashboard serves the loopback address 127.0.0.1 only");
  }
  size_t used = 0;
  int p = -1;
  try {
    p = std::stoi(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (port.empty() || used != port.size() || p < 0 || p > 65535) {
    throw bad("the port is not a number in 0..65535");
  }
  a.port = p;
  return a;
}

std::string chartJsPath() {
  for (const char* p : {"/usr/share/javascript/chart.js/chart.umd.js",
                        "/usr/share/javascript/chart.js/chart.min.js",
                        "/usr/share/javascript/chart.js/Chart.min.js"}) {
    if (std::ifstream(p).good()) return p;
  }
  throw std::runtime_error(
      "Chart.js not found in /usr/share/javascript/chart.js: install it with `sudo apt-get "
      "install libjs-chart.js` (or run tools/setup.sh)");
}

WebServer::WebServer(Session& session, const ListenAddress& address)
    : session_(session), server_(std::make_unique<httplib::Server>()), host_(address.host) {
  chartJs_ = slurp(chartJsPath());
  httplib::Server& s = *server_;
  s.new_task_queue = [] { return new NewestFirstPool(kWorkers); };
  s.set_payload_max_length(kMaxBodyBytes);  // a larger body is answered 413, not read
  s.set_read_timeout(0, kReadTimeoutMs * 1000);
  s.set_write_timeout(2, 0);
  s.set_keep_alive_timeout(kKeepAliveSeconds);
  addRequestChecks();
  addPageRoutes();
  addEventRoute();
  addCommandRoute();
  bindAddress(address);
}

void WebServer::addRequestChecks() {
  httplib::Server& s = *server_;
  // Every route, reads included, answers only requests addressed to this server: exactly one
  // Host, the address it listens on (a DNS-rebinding page names its own host), and at most one
  // Origin, ours. Two headers of a kind, one of them good, are refused, not read as the good one.
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    const std::string port = ":" + std::to_string(port_);
    const auto ours = [&](const std::string& authority) {
      return authority == host_ + port || authority == "localhost" + port;
    };
    const std::string origin = req.get_header_value("Origin");
    const bool oneHost = req.get_header_value_count("Host") == 1;
    const bool atMostOneOrigin = req.get_header_value_count("Origin") <= 1;
    if (!oneHost || !atMostOneOrigin) {
      sendJson(res, 400, {{"error", "one Host header and at most one Origin header"}});
      return httplib::Server::HandlerResponse::Handled;
    }
    if (!ours(req.get_header_value("Host")) ||
        (!origin.empty() && !ours(origin.substr(origin.rfind("http://", 0) == 0 ? 7 : 0)))) {
      sendJson(res, 403, {{"error", "this dashboard answers " + url() + " only"}});
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // SO_REUSEADDR only: httplib's default SO_REUSEPORT let a second dashboard listen on the same
  // port and share the requests with the first.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
}

// The page, Chart.js, the state and the recording.
void WebServer::addPageRoutes() {
  httplib::Server& s = *server_;
  s.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(kPageHtml, "text/html; charset=utf-8");
  });
  s.Get("/chart.js", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(chartJs_, "application/javascript");
  });
  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    uint64_t cursor = 0;
    res.set_header("Cache-Control", "no-store");
    res.set_content(session_.snapshot(cursor), "application/json");
  });
  s.Get("/api/csv", [this](const httplib::Request&, httplib::Response& res) {
    // The recording as last written (every few seconds, replaced whole): never half a file.
    const std::string path = session_.config().csvPath;
    try {
      res.set_content(slurp(path), "text/csv");
      res.set_header("Cache-Control", "no-store");
      res.set_header(
          "Content-Disposition",
          "attachment; filename=\"" + std::filesystem::path(path).filename().string() + "\"");
    } catch (const std::exception&) {
      sendJson(res, 404, {{"error", "no recording written yet (" + path + ")"}});
    }
  });
}

// Server-Sent Events: the snapshot as "hello", then the session's events as they come.
void WebServer::addEventRoute() {
  httplib::Server& s = *server_;
  s.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    if (streams_ >= kMaxEventStreams) {
      sendJson(res, 503,
               {{"error", "at most " + std::to_string(kMaxEventStreams) +
                              " pages at once on this dashboard: close one"}});
      return;
    }
    struct Stream {
      explicit Stream(std::atomic<int>& open) : open(open) { ++open; }
      ~Stream() { --open; }
      std::atomic<int>& open;
      uint64_t cursor = 0;
      std::string hello;
      bool helloSent = false;
      int idle = 0;
    };
    auto stream = std::make_shared<Stream>(streams_);
    stream->hello = session_.snapshot(stream->cursor);
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Accel-Buffering", "no");
    res.set_chunked_content_provider(
        "text/event-stream", [this, stream](size_t, httplib::DataSink& sink) {
          std::string text;
          if (!stream->helloSent) {
            stream->helloSent = true;
            text = "retry: 1000\nevent: hello\ndata: " + stream->hello + "\n\n";
            stream->hello.clear();
          } else if (session_.waitEvents(stream->cursor, text, kEventWait)) {
            stream->idle = 0;
          } else if (session_.stopped()) {
            sink.done();
            return true;
          } else if (++stream->idle >= kKeepAliveEvery) {
            stream->idle = 0;
            text = ": keep-alive\n\n";  // also finds a page that went away
          } else {
            return sink.is_writable();
          }
          return sink.write(text.data(), text.size());
        });
  });
}

// The page's commands for the board.
void WebServer::addCommandRoute() {
  httplib::Server& s = *server_;
  s.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) {
    // Only the page served here (the Host and Origin checked before routing) and a JSON body,
    // which another site's page cannot send without asking first (a CORS preflight, which this
    // server never grants).
    std::string type = req.get_header_value("Content-Type");
    for (char& c : type) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (type.rfind("application/json", 0) != 0) {
      sendJson(res, 415, {{"error", "commands come as application/json: {\"line\": \"...\"}"}});
      return;
    }
    std::string line;
    try {
      const auto body = nlohmann::json::parse(req.body);
      line = body.at("line").get<std::string>();
    } catch (const std::exception&) {
      sendJson(res, 400, {{"error", "expected {\"line\": \"<command>\"}"}});
      return;
    }
    const Session::Submitted s = session_.submit(line);
    if (!s.accepted) {
      sendJson(res, s.invalid ? 400 : 409, {{"error", s.error}});
      return;
    }
    sendJson(res, 200, {{"id", s.id}});
  });
}

void WebServer::bindAddress(const ListenAddress& address) {
  httplib::Server& s = *server_;
  if (address.port == 0) {
    port_ = s.bind_to_any_port(host_);
  } else {
    port_ = s.bind_to_port(host_.c_str(), address.port) ? address.port : -1;
  }
  if (port_ <= 0) {
    throw std::runtime_error("cannot listen on " + host_ + ":" + std::to_string(address.port) +
                             " (in use? give another with --listen 127.0.0.1:PORT)");
  }
}

WebServer::~WebServer() {
  stop();
}

std::string WebServer::url() const {
  return "http://" + host_ + ":" + std::to_string(port_);
}

void WebServer::start() {
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // httplib's stop() does nothing before the loop runs: a stop right after the start would
  // leave it listening and the join waiting forever.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!server_->is_running() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void WebServer::stop() {
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace dashboard
}  // namespace lazo
