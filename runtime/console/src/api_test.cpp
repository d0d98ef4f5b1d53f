#include "floorcast/console/api.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fixture.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"
#include "png_decode.hpp"

namespace floorcast::console {
namespace {

std::string refusal(std::string_view body, const Site& site) {
  try {
    parse_request(body, site);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "accepted";
}

class Api : public ::testing::Test {
 protected:
  floorcast::testing::TempDir dir;
  Site site = testing::write_fixture_site(dir.path());
};

TEST_F(Api, SiteJsonListsModulesFloorsAndPortals) {
  const std::string j = site_json(site);
  EXPECT_NE(j.find(R"({"id":0,"name":"Test hall","floor":0,"origin":[0,0],"resolution":0.05,)"
                   R"("rows":120,"cols":200,"map":"/api/map/0.png"})"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find(R"("origin":[2,1])"), std::string::npos) << j;
  EXPECT_NE(j.find(R"("floors":[{"floor":0,"modules":[0]},{"floor":1,"modules":[1]}])"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find(R"({"id":"lift-a","kind":"lift","ends":[{"module":0,"a":{"x":9.9,"y":4},)"
                   R"("b":{"x":9.9,"y":5}},{"module":1,"a":{"x":7.9,"y":3})"),
            std::string::npos)
      << j;
}

TEST_F(Api, StatusJsonCarriesEveryFieldAndTheTwoSigmaEllipse) {
  robot::Status s;
  s.sequence = 7;
  s.t_s = 12.5;
  s.state = robot::RunState::driving;
  s.message = "25 percent";
  s.module = 1;
  s.floor = 1;
  s.localized = true;
  s.pose = {3.0, 2.0, 0.5};
  // Variance 0.04 m^2 along y, 0.01 along x: the major semi-axis (2 sigma) 0.4 m along y.
  s.covariance.diagonal() << 0.01, 0.04, 0.0025;
  s.particles = {{1, 2, 0.25}, {3, 4, -1}};
  s.scan = {{5, 6}};
  s.path = {{3, 2}, {4, 2}};
  s.has_goal = true;
  s.goal_module = 1;
  s.goal = {4, 2};
  s.progress = 0.25;
  s.battery = {1348, 2696, 15.1, -0.8, 0};
  s.cycle = {1, 2, 3, 4, 10.5};
  const std::vector<double> recent{9.5, 10.5};
  const std::string j = status_json(s, recent);
  for (const char* part :
       {R"("sequence":7,"t":12.5,"state":"driving","message":"25 percent","module":1,"floor":1,)",
        R"("localized":true,"pose":{"x":3,"y":2,"theta":0.5},)",
        R"("covariance":[0.01,0,0,0,0.04,0,0,0,0.0025],)",
        R"("heading_sigma":0.05,"lost":0,"particles":[1,2,0.25,3,4,-1],"scan":[5,6],)",
        R"("path":[3,2,4,2],"has_goal":true,"goal_module":1,"goal":{"x":4,"y":2},)",
        R"("progress":0.25,"battery":{"fraction":0.5,"charge_mah":1348,"capacity_mah":2696,)",
        R"("voltage_v":15.1,"current_a":-0.8,"charging_state":0},)",
        R"("cycle":{"sensors_ms":1,"lidar_ms":2,"localization_ms":3,"navigation_ms":4,)"
        R"("total_ms":10.5},"recent_total_ms":[9.5,10.5]})"})
    EXPECT_NE(j.find(part), std::string::npos) << part << "\nin " << j;
  const auto at = j.find("\"ellipse\":{\"major\":");
  ASSERT_NE(at, std::string::npos) << j;
  EXPECT_EQ(j.substr(at, 48), R"("ellipse":{"major":0.4,"minor":0.2,"angle":1.570)") << j;
}

TEST_F(Api, ParsesEveryRequestKind) {
  const auto start =
      parse_request(R"({"kind":"set_start","module":1,"x":3,"y":2.5,"theta":7})", site);
  EXPECT_EQ(start.kind, robot::Request::Kind::set_start);
  EXPECT_EQ(start.module, 1);
  EXPECT_DOUBLE_EQ(start.pose.x, 3.0);
  EXPECT_DOUBLE_EQ(start.pose.y, 2.5);
  EXPECT_NEAR(start.pose.theta, 7 - 2 * std::numbers::pi, 1e-12);  // wrapped
  const auto goal = parse_request(R"({"kind":"set_goal","module":0,"x":9.5,"y":0.5})", site);
  EXPECT_EQ(goal.kind, robot::Request::Kind::set_goal);
  EXPECT_EQ(goal.module, 0);
  EXPECT_DOUBLE_EQ(goal.pose.x, 9.5);
  EXPECT_EQ(parse_request(R"({"kind":"global","module":1})", site).kind,
            robot::Request::Kind::global);
  EXPECT_EQ(parse_request(R"({"kind":"stop"})", site).kind, robot::Request::Kind::stop);
  EXPECT_EQ(parse_request(R"({"kind":"resume","module":99})", site).kind,
            robot::Request::Kind::resume);
}

TEST_F(Api, RefusalsNameTheMember) {
  EXPECT_EQ(refusal(R"({"module":0})", site), "member \"kind\": required");
  EXPECT_EQ(refusal(R"({"kind":3})", site), "member \"kind\": expected a string");
  EXPECT_EQ(refusal(R"({"kind":"fly"})", site),
            "member \"kind\": \"fly\" is not one of set_start, global, set_goal, stop, resume");
  EXPECT_EQ(refusal(R"({"kind":"stop","speed":1})", site),
            "member \"speed\": unknown (expected kind, module, x, y, theta)");
  EXPECT_EQ(refusal(R"({"kind":"global"})", site),
            "member \"module\": required for kind \"global\"");
  EXPECT_EQ(refusal(R"({"kind":"global","module":"0"})", site),
            "member \"module\": expected a number, got a string");
  EXPECT_EQ(refusal(R"({"kind":"global","module":0.5})", site),
            "member \"module\": expected a module id, got 0.5");
  EXPECT_EQ(refusal(R"({"kind":"global","module":5})", site),
            "member \"module\": no module 5 in the site");
  EXPECT_EQ(refusal(R"({"kind":"set_goal","module":0,"y":1})", site),
            "member \"x\": required for kind \"set_goal\"");
  EXPECT_EQ(refusal(R"({"kind":"set_goal","module":0,"x":10.5,"y":1})", site),
            "member \"x\": 10.5 m is outside module 0's map [0, 10]");
  EXPECT_EQ(refusal(R"({"kind":"set_goal","module":1,"x":3,"y":0.5})", site),
            "member \"y\": 0.5 m is outside module 1's map [1, 5]");
  EXPECT_EQ(refusal(R"({"kind":"set_start","module":0,"x":1,"y":1})", site),
            "member \"theta\": required for kind \"set_start\"");
  EXPECT_EQ(refusal(R"({"kind":"set_start","module":0,"x":1,"y":1,"theta":180})", site),
            "member \"theta\": 180 rad (expected radians, |theta| <= 100)");
  EXPECT_EQ(refusal("{\"kind\":\"stop\"", site), "malformed JSON: expected ',' or '}' at the end");
}

TEST_F(Api, MapPngIsTheGridWithRowZeroAtTheBottom) {
  const auto grid = testing::fixture_grid(1);  // 120 x 80 cells, unknown lower-left corner
  const auto png = map_png(grid);
  const auto img = testing::decode_png(std::string(png.begin(), png.end()));
  ASSERT_EQ(img.width, 120);
  ASSERT_EQ(img.height, 80);
  EXPECT_EQ(img.at(60, 0, 0), 40);    // top row: the border wall
  EXPECT_EQ(img.at(60, 40, 0), 255);  // free inside
  EXPECT_EQ(img.at(5, 75, 0), 190);   // grid rows 0..9, cols 0..9 unknown: the image's bottom
  EXPECT_EQ(img.at(1, 5, 0), 40);     // the left wall at the top: the unknown corner is not there
}

TEST_F(Api, MapPngReducesAHugeGridKeepingWalls) {
  artifacts::OccupancyGrid grid(core::GridGeometry(10, kMaxMapSide + 1, 0.05),
                                artifacts::Cell::Free);
  grid.set({9, 3}, artifacts::Cell::Occupied);  // the top row
  const auto img = testing::decode_png([&] {
    const auto p = map_png(grid);
    return std::string(p.begin(), p.end());
  }());
  EXPECT_EQ(img.width, (kMaxMapSide + 2) / 2);  // factor 2
  EXPECT_EQ(img.height, 5);
  EXPECT_EQ(img.at(1, 0, 0), 40);  // cells (8..9, 2..3) hold the wall
  EXPECT_EQ(img.at(2, 0, 0), 255);
  EXPECT_EQ(img.at(1, 1, 0), 255);
}

TEST(Address, ParsesAndClassifies) {
  auto a = parse_address("127.0.0.1:8080");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8080);
  EXPECT_TRUE(a.loopback());
  EXPECT_TRUE(parse_address("127.1.2.3:0").loopback());
  a = parse_address("localhost:80");
  EXPECT_EQ(a.host, "127.0.0.1");
  a = parse_address("[::1]:9000");
  EXPECT_EQ(a.host, "::1");
  EXPECT_TRUE(a.loopback());
  EXPECT_FALSE(parse_address("0.0.0.0:8080").loopback());
  EXPECT_FALSE(parse_address("192.168.1.5:8080").loopback());
  EXPECT_FALSE(parse_address("[::]:8080").loopback());
}

TEST(Address, RefusesWhatIsNotHostColonPort) {
  auto why = [](const char* text) {
    try {
      parse_address(text);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(why("8080"), "address '8080': expected HOST:PORT, e.g. 127.0.0.1:8080");
  EXPECT_EQ(why("127.0.0.1:"), "address '127.0.0.1:': port '' is not a number 0..65535");
  EXPECT_EQ(why("127.0.0.1:65536"),
            "address '127.0.0.1:65536': port '65536' is not a number 0..65535");
  EXPECT_EQ(why("127.0.0.1:80x"), "address '127.0.0.1:80x': port '80x' is not a number 0..65535");
  EXPECT_EQ(why("127.0.0.1:-1"), "address '127.0.0.1:-1': port '-1' is not a number 0..65535");
  EXPECT_EQ(why("robot.local:80"),
            "address 'robot.local:80': host 'robot.local' is not an IPv4 "
            "address (a.b.c.d), localhost or [IPv6]");
  EXPECT_EQ(why("[zz]:80"), "address '[zz]:80': 'zz' is not an IPv6 address");
  EXPECT_EQ(why("::1:80"),
            "address '::1:80': host '::1' is not an IPv4 address (a.b.c.d), "
            "localhost or [IPv6]");
}

}  // namespace
}  // namespace floorcast::console
