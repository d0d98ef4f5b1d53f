// The console server over real HTTP on loopback, with cpp-httplib's client.
#include "floorcast/console/server.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <thread>

#include "fixture.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"
#include "png_decode.hpp"

namespace floorcast::console {
namespace {

using namespace std::chrono_literals;

class ServerTest : public ::testing::Test {
 protected:
  floorcast::testing::TempDir dir;
  Site site = testing::write_fixture_site(dir.path());
  robot::StatusBoard board;

  // Keep-alive comments every 100 ms, so a test's stream reader notices its end quickly.
  static ServerOptions quick() {
    ServerOptions o;
    o.keep_alive = std::chrono::milliseconds(100);
    return o;
  }
  std::unique_ptr<Server> serve(ServerOptions o = quick()) {
    return std::make_unique<Server>(board, site, parse_address("127.0.0.1:0"), o);
  }
  static httplib::Client client(const Server& s) {
    httplib::Client c("127.0.0.1", s.port());
    c.set_read_timeout(5, 0);
    return c;
  }
  static httplib::Result post(httplib::Client& c, const std::string& body,
                              const httplib::Headers& h = {}) {
    return c.Post("/api/request", h, body, "application/json");
  }
};

// Reads an event stream on its own thread, keeping every byte, until told to stop or the
// server ends it.
class StreamReader {
 public:
  explicit StreamReader(int port) {
    thread_ = std::thread([this, port] {
      httplib::Client c("127.0.0.1", port);
      c.set_read_timeout(20, 0);
      const auto r = c.Get("/api/events", [&](const char* data, std::size_t n) {
        std::lock_guard lock(mutex_);
        text_.append(data, n);
        return !quit_;
      });
      status_ = r ? r->status : -1;
      ended_ = true;
    });
  }
  ~StreamReader() {
    quit_ = true;
    thread_.join();
  }
  std::string text() {
    std::lock_guard lock(mutex_);
    return text_;
  }
  // Waits until the stream's text contains `what`.
  bool wait_for(const std::string& what, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (text().find(what) != std::string::npos) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  std::atomic<bool> ended_{false};
  std::atomic<int> status_{0};

 private:
  std::atomic<bool> quit_{false};
  std::mutex mutex_;
  std::string text_;
  std::thread thread_;
};

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_F(ServerTest, ServesThePageFromTheBinary) {
  const auto server = serve();
  auto c = client(*server);
  const auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->body.find("<title>floorcast console</title>"), std::string::npos);
  const auto js = c.Get("/console.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_NE(js->body.find("new EventSource('/api/events')"), std::string::npos);
  const auto css = c.Get("/console.css");
  ASSERT_TRUE(css);
  EXPECT_EQ(css->get_header_value("Content-Type"), "text/css; charset=utf-8");
  // Byte for byte the files of runtime/console/web/ (the embedding changes nothing).
  for (const char* name : {"index.html", "console.js", "console.css"}) {
    const auto r = c.Get(std::string("/") + (name == std::string("index.html") ? "" : name));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->body, floorcast::testing::read_text(std::filesystem::path(CONSOLE_WEB_DIR) / name))
        << name;
  }
  const auto missing = c.Get("/nothing");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(server->url(), "http://127.0.0.1:" + std::to_string(server->port()) + "/");
}

TEST_F(ServerTest, SiteAndMaps) {
  const auto server = serve();
  auto c = client(*server);
  const auto s = c.Get("/api/site");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(s->body, site_json(site));
  for (int pass = 0; pass < 2; ++pass) {  // the second from the cache
    const auto png = c.Get("/api/map/1.png");
    ASSERT_TRUE(png);
    ASSERT_EQ(png->status, 200);
    EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
    const auto img = testing::decode_png(png->body);
    EXPECT_EQ(img.width, 120);
    EXPECT_EQ(img.height, 80);
  }
  const auto none = c.Get("/api/map/7.png");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 404);
  EXPECT_EQ(none->body, "no module 7 in the site\n");
  EXPECT_EQ(c.Get("/api/map/99999999999.png")->status, 404);
}

TEST_F(ServerTest, ABrokenGridIsA500NamingTheFile) {
  const auto server = serve();
  testing::write_fixture_site(dir.path());  // the cache is empty: break the file it will read
  floorcast::testing::write_text(dir / "00/grid.h5", "not hdf5");
  auto c = client(*server);
  const auto r = c.Get("/api/map/0.png");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 500);
  EXPECT_NE(r->body.find("grid.h5"), std::string::npos) << r->body;
}

TEST_F(ServerTest, StatusIsTheLatestWithTheCycleHistory) {
  ServerOptions o = quick();
  o.recent_cycles = 3;
  const auto server = serve(o);
  auto c = client(*server);
  EXPECT_NE(c.Get("/api/status")->body.find("\"sequence\":0,"), std::string::npos);
  robot::Status s;
  s.state = robot::RunState::driving;
  for (int i = 1; i <= 5; ++i) {
    s.cycle.total_ms = i;
    board.publish(s);
    std::this_thread::sleep_for(20ms);  // the watcher sees each (it follows every status)
  }
  std::string body;
  for (int tries = 0; tries < 100; ++tries) {
    body = c.Get("/api/status")->body;
    if (body.find("\"recent_total_ms\":[3,4,5]") != std::string::npos) break;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_NE(body.find("\"sequence\":5,"), std::string::npos) << body;
  EXPECT_NE(body.find("\"state\":\"driving\""), std::string::npos) << body;
  EXPECT_NE(body.find("\"recent_total_ms\":[3,4,5]"), std::string::npos) << body;
}

TEST_F(ServerTest, RequestsReachTheBoard) {
  const auto server = serve();
  auto c = client(*server);
  const auto r = post(c, R"({"kind":"set_goal","module":1,"x":4.5,"y":2})");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, "{\"accepted\":true}");
  ASSERT_EQ(post(c, R"({"kind":"stop"})")->status, 200);
  robot::Request got;
  ASSERT_TRUE(board.take_request(got));
  EXPECT_EQ(got.kind, robot::Request::Kind::set_goal);
  EXPECT_EQ(got.module, 1);
  EXPECT_DOUBLE_EQ(got.pose.x, 4.5);
  ASSERT_TRUE(board.take_request(got));
  EXPECT_EQ(got.kind, robot::Request::Kind::stop);
  EXPECT_FALSE(board.take_request(got));
}

TEST_F(ServerTest, RefusesBadRequestsWithAMessage) {
  const auto server = serve();
  auto c = client(*server);
  auto r = post(c, R"({"kind":"set_goal","module":1,"x":40,"y":2})");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(r->body, "request refused: member \"x\": 40 m is outside module 1's map [2, 8]\n");
  r = post(c, "{\"kind\":");
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(r->body, "request refused: malformed JSON: expected a string or a number at the end\n");
  // A form post, which a page of another site may send without asking: refused.
  r = c.Post("/api/request", "kind=stop", "application/x-www-form-urlencoded");
  EXPECT_EQ(r->status, 415);
  r = post(c, R"({"kind":"stop"})", {{"Origin", "http://evil.example"}});
  EXPECT_EQ(r->status, 403);
  EXPECT_EQ(r->body, "request refused: from another origin (http://evil.example)\n");
  r = post(c, R"({"kind":"stop"})",
           {{"Origin", "http://127.0.0.1:" + std::to_string(server->port())}});
  EXPECT_EQ(r->status, 200);
  r = post(c, std::string(5000, ' '));
  EXPECT_EQ(r->status, 413);  // over the payload limit: refused before it is read
  robot::Request got;
  ASSERT_TRUE(board.take_request(got));  // the same-origin stop only
  EXPECT_FALSE(board.take_request(got));
}

TEST_F(ServerTest, RefusesAForeignHostHeader) {
  const auto server = serve();
  auto c = client(*server);
  const auto r = c.Get("/api/status", {{"Host", "evil.example:8080"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_EQ(c.Get("/api/status", {{"Host", "localhost:8080"}})->status, 200);
}

TEST_F(ServerTest, EventsDeliverAPublishedStatus) {
  const auto server = serve();
  StreamReader stream(server->port());
  ASSERT_TRUE(stream.wait_for("retry: 1000\n\n", 2s)) << stream.text();
  robot::Status s;
  s.message = "25 percent";
  board.publish(s);
  ASSERT_TRUE(stream.wait_for("\"message\":\"25 percent\"", 2s)) << stream.text();
  const std::string text = stream.text();
  EXPECT_NE(text.find("event: status\nid: 1\ndata: {\"sequence\":1,"), std::string::npos) << text;
  EXPECT_EQ(text.substr(text.size() - 2), "\n\n");
}

TEST_F(ServerTest, EventsAreRateLimitedAndTheLastOneArrives) {
  ServerOptions o = quick();
  o.min_event_interval = 200ms;
  const auto server = serve(o);
  StreamReader stream(server->port());
  ASSERT_TRUE(stream.wait_for("retry:", 2s));
  robot::Status s;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 100; ++i) {  // 100 Hz for a second
    board.publish(s);
    std::this_thread::sleep_for(10ms);
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(stream.wait_for("id: 100\n", 2s)) << stream.text();  // the trailing edge
  const int events = count(stream.text(), "event: status");
  EXPECT_GE(events, 3);
  EXPECT_LE(events, int(elapsed_s / 0.2) + 2) << elapsed_s << " s";
}

TEST_F(ServerTest, StoppingEndsOpenStreamsPromptly) {
  auto server = serve(ServerOptions{});  // keep-alive comments only every 2 s
  StreamReader a(server->port()), b(server->port());
  ASSERT_TRUE(a.wait_for("retry:", 2s));
  ASSERT_TRUE(b.wait_for("retry:", 2s));
  const auto t0 = std::chrono::steady_clock::now();
  server.reset();
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(took, 1s) << std::chrono::duration<double>(took).count() << " s";
  for (int i = 0; i < 200 && !(a.ended_ && b.ended_); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_TRUE(a.ended_);
  EXPECT_TRUE(b.ended_);
}

TEST_F(ServerTest, TooManyStreamsGet503) {
  ServerOptions o = quick();
  o.max_streams = 1;
  const auto server = serve(o);
  StreamReader first(server->port());
  ASSERT_TRUE(first.wait_for("retry:", 2s));
  auto c = client(*server);
  const auto r = c.Get("/api/events");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_EQ(c.Get("/api/status")->status, 200);  // short requests still served
}

TEST_F(ServerTest, AStreamWhoseClientLeftFreesItsSlot) {
  ServerOptions o = quick();
  o.max_streams = 1;
  const auto server = serve(o);
  {
    StreamReader gone(server->port());
    ASSERT_TRUE(gone.wait_for("retry:", 2s));
  }  // the client hangs up
  bool served = false;
  for (int i = 0; i < 40 && !served; ++i) {
    StreamReader next(server->port());
    served = next.wait_for("retry:", 100ms);
  }
  EXPECT_TRUE(served) << "the slot of the stream that left was never freed";
}

TEST_F(ServerTest, AClosedBoardEndsNothingButStaysQuiet) {
  const auto server = serve();
  board.close();
  std::this_thread::sleep_for(300ms);  // the watcher must not spin on the closed board
  auto c = client(*server);
  EXPECT_EQ(c.Get("/api/status")->status, 200);
}

TEST_F(ServerTest, ATakenPortIsAClearError) {
  const auto first = serve();
  try {
    Server second(board, site, parse_address("127.0.0.1:" + std::to_string(first->port())));
    FAIL() << "bound twice";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "console: cannot listen on 127.0.0.1:" + std::to_string(first->port()) +
                  " (the port is taken, e.g. by another floorcast run, or the address is not "
                  "this machine's)");
  }
}

TEST_F(ServerTest, StartServesLoopbackAndRefusesRemoteUnlessAllowed) {
  const auto local = start(board, site, "127.0.0.1:0", false);
  EXPECT_GT(local->port(), 0);
  try {
    start(board, site, "0.0.0.0:0", false);
    FAIL() << "served to the network";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs --http-allow-remote"), std::string::npos)
        << e.what();
  }
  const auto remote = start(board, site, "0.0.0.0:0", true);
  httplib::Client c("127.0.0.1", remote->port());
  EXPECT_EQ(c.Get("/api/site")->status, 200);
  EXPECT_THROW(start(board, site, "127.0.0.1:http", false), core::Error);
}

}  // namespace
}  // namespace floorcast::console
