#include "floorcast/console/server.hpp"

#include <httplib.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/console/json.hpp"
#include "floorcast/core/error.hpp"
#include "web_assets.hpp"

namespace floorcast::console {

namespace {

// How long a blocked wait may hold a thread before it looks at the stop flag again: the bound
// on how long the destructor waits for the status watcher.
constexpr std::chrono::milliseconds kPoll{100};

std::string host_for_url(const std::string& host) {
  return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

// The Host header's name part, without the port ("[::1]:8080" -> "[::1]").
std::string_view host_name(std::string_view host) {
  if (!host.empty() && host.front() == '[') {
    const auto close = host.find(']');
    return close == std::string_view::npos ? host : host.substr(0, close + 1);
  }
  return host.substr(0, host.find(':'));
}

}  // namespace

struct Server::Impl {
  Impl(robot::StatusBoard& b, Site s, const Address& a, ServerOptions o)
      : board(b), site(std::move(s)), address(a), options(o) {}

  robot::StatusBoard& board;
  const Site site;
  Address address;
  const ServerOptions options;
  httplib::Server http;
  std::thread listener, watcher;
  std::atomic<bool> listener_done{false};

  std::mutex mutex;  // guards everything below
  std::condition_variable changed;
  bool stopping = false;
  std::shared_ptr<const std::string> json;  // the newest status as JSON (null: none yet)
  std::uint64_t json_sequence = 0;
  std::deque<double> recent_total_ms;
  std::map<int, std::shared_ptr<const std::string>> maps;  // module -> PNG bytes
  std::size_t streams = 0;

  std::string current_json() {
    std::vector<double> recent;
    {
      std::lock_guard lock(mutex);
      recent.assign(recent_total_ms.begin(), recent_total_ms.end());
    }
    return status_json(board.latest(), recent);
  }

  // Follows every published status (for the cycle history) and turns the newest into JSON
  // at most once per min_event_interval, trailing edge included, so the last status of a
  // burst is always sent.
  void watch() {
    using Clock = std::chrono::steady_clock;
    robot::Status s;
    std::uint64_t seen = 0;
    bool pending = false;
    Clock::time_point last_build = Clock::now() - options.min_event_interval;
    std::vector<double> recent;
    while (true) {
      {
        std::lock_guard lock(mutex);
        if (stopping) return;
      }
      auto timeout = kPoll;
      if (pending) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            last_build + options.min_event_interval - Clock::now());
        timeout = std::clamp(left, std::chrono::milliseconds{0}, kPoll);
      }
      if (board.wait_newer(seen, timeout, s)) {
        seen = s.sequence;
        pending = true;
        std::lock_guard lock(mutex);
        recent_total_ms.push_back(s.cycle.total_ms);
        while (recent_total_ms.size() > options.recent_cycles) recent_total_ms.pop_front();
      } else if (board.closed()) {
        // A closed board returns at once: wait on our own stop flag instead of spinning.
        std::unique_lock lock(mutex);
        changed.wait_for(lock, timeout, [&] { return stopping; });
      }
      if (pending && Clock::now() - last_build >= options.min_event_interval) {
        {
          std::lock_guard lock(mutex);
          recent.assign(recent_total_ms.begin(), recent_total_ms.end());
        }
        auto text = std::make_shared<const std::string>(status_json(s, recent));
        {
          std::lock_guard lock(mutex);
          json = std::move(text);
          json_sequence = seen;
        }
        changed.notify_all();
        pending = false;
        last_build = Clock::now();
      }
    }
  }

  void stream_events(const httplib::Request&, httplib::Response& res) {
    {
      std::lock_guard lock(mutex);
      if (streams >= options.max_streams) {
        res.status = 503;
        res.set_content(
            "too many open event streams (at most " + std::to_string(options.max_streams) + ")\n",
            "text/plain");
        return;
      }
      ++streams;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, last = std::uint64_t{0}, first = true](std::size_t,
                                                      httplib::DataSink& sink) mutable {
          std::string chunk;
          std::shared_ptr<const std::string> text;
          bool end = false;
          {
            std::unique_lock lock(mutex);
            if (first) {
              chunk = "retry: 1000\n\n";  // the browser reconnects after a second
            } else {
              changed.wait_for(lock, options.keep_alive,
                               [&] { return stopping || json_sequence > last; });
            }
            end = stopping;
            if (!end && json_sequence > last) {
              last = json_sequence;
              text = json;
            }
          }
          if (end) {
            sink.done();
            return true;
          }
          if (text) {
            chunk += "event: status\nid: " + std::to_string(last) + "\ndata: ";
            chunk += *text;  // JSON from JsonWriter holds no raw newline
            chunk += "\n\n";
          } else if (!first) {
            chunk += ": keep-alive\n\n";
          }
          first = false;
          return sink.write(chunk.data(), chunk.size());
        },
        [this](bool) {
          std::lock_guard lock(mutex);
          --streams;
        });
  }

  void post_request(const httplib::Request& req, httplib::Response& res) {
    // A page of another origin can send a "simple" cross-origin POST without asking; demanding
    // JSON's media type forces a CORS preflight, which this server never grants, and a
    // browser's Origin header must name this server.
    const std::string type = req.get_header_value("Content-Type");
    if (type.rfind("application/json", 0) != 0) {
      res.status = 415;
      res.set_content("request refused: Content-Type must be application/json\n", "text/plain");
      return;
    }
    if (req.has_header("Origin")) {
      const std::string origin = req.get_header_value("Origin");
      if (origin != "http://" + req.get_header_value("Host")) {
        res.status = 403;
        res.set_content("request refused: from another origin (" + origin + ")\n", "text/plain");
        return;
      }
    }
    robot::Request r;
    try {
      r = parse_request(req.body, site);
    } catch (const core::Error& e) {
      res.status = 400;
      res.set_content(std::string("request refused: ") + e.what() + "\n", "text/plain");
      return;
    }
    board.request(r);
    res.set_content("{\"accepted\":true}", "application/json");
  }

  void get_map(const httplib::Request& req, httplib::Response& res) {
    const std::string id_text = req.matches[1];
    const int id = id_text.size() <= 6 ? std::stoi(id_text) : -1;
    const SiteModule* m = site.find(id);
    if (!m) {
      res.status = 404;
      res.set_content("no module " + id_text + " in the site\n", "text/plain");
      return;
    }
    std::shared_ptr<const std::string> png;
    {
      std::lock_guard lock(mutex);
      if (auto it = maps.find(id); it != maps.end()) png = it->second;
    }
    if (!png) {
      try {
        const auto bytes = map_png(artifacts::read_grid_file(m->grid_file).grid);
        png = std::make_shared<const std::string>(bytes.begin(), bytes.end());
      } catch (const core::Error& e) {
        res.status = 500;
        res.set_content(std::string("map of module ") + id_text + ": " + e.what() + "\n",
                        "text/plain");
        return;
      }
      std::lock_guard lock(mutex);
      maps.emplace(id, png);
    }
    res.set_header("Cache-Control", "max-age=600");
    res.set_content(*png, "image/png");
  }

  // When bound to loopback, a Host header that names another machine is a DNS-rebinding page
  // reaching the console through the browser: refused.
  bool host_allowed(const httplib::Request& req) const {
    if (!address.loopback()) return true;
    const std::string host = req.get_header_value("Host");
    const std::string_view name = host_name(host);
    if (name == "localhost" || name == "[::1]") return true;
    in_addr v4{};
    const std::string n(name);
    return inet_pton(AF_INET, n.c_str(), &v4) == 1 && (ntohl(v4.s_addr) >> 24) == 127;
  }

  void routes() {
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (host_allowed(req)) return httplib::Server::HandlerResponse::Unhandled;
      res.status = 403;
      res.set_content("refused: Host '" + req.get_header_value("Host") +
                          "' is not this machine's loopback address\n",
                      "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    });
    for (const auto& a : web::assets()) {
      const std::string path = a.path == "/index.html" ? "/" : std::string(a.path);
      http.Get(path, [a](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-cache");
        res.set_content(a.body.data(), a.body.size(), std::string(a.content_type));
      });
    }
    http.Get("/api/site", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(site_json(site), "application/json");
    });
    http.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-cache");
      res.set_content(current_json(), "application/json");
    });
    http.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) {
      stream_events(req, res);
    });
    http.Post("/api/request", [this](const httplib::Request& req, httplib::Response& res) {
      post_request(req, res);
    });
    http.Get(R"(/api/map/(\d+)\.png)",
             [this](const httplib::Request& req, httplib::Response& res) { get_map(req, res); });
  }
};

Server::Server(robot::StatusBoard& board, Site site, const Address& address, ServerOptions options)
    : impl_(std::make_unique<Impl>(board, std::move(site), address, options)) {
  auto& http = impl_->http;
  const std::size_t threads = options.max_streams + 4;  // the streams plus the short requests
  http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  http.set_keep_alive_timeout(2);
  http.set_read_timeout(5, 0);
  http.set_write_timeout(5, 0);
  http.set_payload_max_length(FlatObject::kMaxBytes);
  // httplib's default sets SO_REUSEPORT, with which a second floorcast would bind the same
  // port and share the connections silently. SO_REUSEADDR alone still allows a restart while
  // the previous run's connections linger in TIME_WAIT, and refuses a port that is listened on.
  http.set_socket_options([](int sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  impl_->routes();
  const std::string where = host_for_url(address.host) + ":" + std::to_string(address.port);
  if (address.port == 0) {
    const int port = http.bind_to_any_port(address.host);
    if (port <= 0)
      core::fail("console: cannot listen on ", where, " (not an address of this machine?)");
    impl_->address.port = port;
  } else if (!http.bind_to_port(address.host, address.port)) {
    core::fail("console: cannot listen on ", where,
               " (the port is taken, e.g. by another floorcast run, or the address is not this "
               "machine's)");
  }
  impl_->watcher = std::thread([this] { impl_->watch(); });
  impl_->listener = std::thread([this] {
    impl_->http.listen_after_bind();
    impl_->listener_done = true;
  });
  // httplib's stop() only stops a server that is already running: wait until it runs (or the
  // listener gave up at once), so that a Server destroyed right away still joins.
  while (!impl_->http.is_running()) {
    if (impl_->listener_done) {
      impl_->listener.join();
      {
        std::lock_guard lock(impl_->mutex);
        impl_->stopping = true;
      }
      impl_->watcher.join();
      core::fail("console: the server on ", where, " did not start");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

Server::~Server() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->changed.notify_all();
  impl_->http.stop();
  if (impl_->listener.joinable()) impl_->listener.join();
  if (impl_->watcher.joinable()) impl_->watcher.join();
}

int Server::port() const { return impl_->address.port; }

std::string Server::url() const {
  return "http://" + host_for_url(impl_->address.host) + ":" + std::to_string(port()) + "/";
}

std::unique_ptr<Server> start(robot::StatusBoard& board, const Site& site,
                              const std::string& address, bool allow_remote) {
  const Address a = parse_address(address);
  if (!a.loopback() && !allow_remote)
    core::fail("--http ", address,
               ": not a loopback address; the console can drive the robot and has no "
               "authentication, so serving it to the network needs --http-allow-remote");
  return std::make_unique<Server>(board, site, a);
}

}  // namespace floorcast::console
