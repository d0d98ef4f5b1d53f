// The campus: three floors of five modules strung along one corridor spine (y 8.5..11.5 m in
// every module, so the doors between neighbours line up), rooms on both sides of it, and two
// lift shafts stacked through the floors. Route 0 -> 14: doors 0-1-2, lift 2-7-12, doors
// 12-13-14. Dimensions are those of a plausible teaching building: 0.3 m exterior walls,
// 0.15 m partitions, 0.9 m office doors, 1.2 m doors between modules.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "campus.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::campus {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kExt = 0.30;                    // exterior wall thickness
constexpr double kInt = 0.15;                    // partition thickness
constexpr double kCy0 = 8.5, kCy1 = 11.5;        // corridor spine
constexpr double kDoorY0 = 9.4, kDoorY1 = 10.6;  // doors between modules (1.2 m)
constexpr double kOfficeDoor = 0.9;
constexpr double kLiftSide = 2.2;  // shaft outer side; 0.2 m walls, 1.0 m door

struct Span {
  double a, b;
};

// Solid from lo to hi across [s0, s1] along the other axis, minus the openings (recorded in
// m.openings, where an architect's print draws its door symbols).
void cut(ModuleDesign& m, bool horizontal, double lo, double hi, double s0, double s1,
         std::vector<Span> openings) {
  std::vector<Rect>& out = m.walls;
  std::sort(openings.begin(), openings.end(), [](Span x, Span y) { return x.a < y.a; });
  double s = s0;
  auto emit = [&](double a, double b) {
    if (b - a < 1e-9) return;
    out.push_back(horizontal ? Rect{a, lo, b, hi} : Rect{lo, a, hi, b});
  };
  for (const Span& o : openings) {
    m.openings.push_back({horizontal, lo, hi, o.a, o.b});
    emit(s, std::max(s, o.a));
    s = std::max(s, o.b);
  }
  emit(s, s1);
}

// A zone: the room area on one side of the corridor between two partitions.
struct Region {
  double x0, x1, y0, y1;
  bool above;  // north of the corridor (its corridor wall is at y0)
  double cx() const { return 0.5 * (x0 + x1); }
  double cy() const { return 0.5 * (y0 + y1); }
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};

class Builder {
 public:
  Builder(ModuleDesign& m, bool door_left, bool door_right) : m_(m) {
    const double W = m.width_m, H = m.height_m;
    std::vector<Span> left, right;
    if (door_left) left.push_back({kDoorY0, kDoorY1});
    if (door_right) right.push_back({kDoorY0, kDoorY1});
    cut(m, true, 0, kExt, 0, W, {});
    cut(m, true, H - kExt, H, 0, W, {});
    cut(m, false, 0, kExt, 0, H, left);
    cut(m, false, W - kExt, W, 0, H, right);
    m.seeds.push_back({W / 2, 0.5 * (kCy0 + kCy1)});
  }

  using ZoneFn = std::function<void(const Region&)>;
  // Splits one side of the corridor into zones by weight, with partitions between them, then
  // builds the corridor wall with every zone's openings.
  void side(bool above, const std::vector<std::pair<double, ZoneFn>>& zones) {
    const double x0 = kExt, x1 = m_.width_m - kExt;
    const double y0 = above ? kCy1 + kInt : kExt;
    const double y1 = above ? m_.height_m - kExt : kCy0 - kInt;
    double total = 0;
    for (const auto& z : zones) total += z.first;
    double x = x0;
    openings_.clear();
    for (std::size_t i = 0; i < zones.size(); ++i) {
      const double xe = i + 1 == zones.size() ? x1 : x + (x1 - x0) * zones[i].first / total;
      const double za = i == 0 ? x : x + kInt / 2, zb = i + 1 == zones.size() ? xe : xe - kInt / 2;
      if (i + 1 < zones.size()) m_.walls.push_back({xe - kInt / 2, y0, xe + kInt / 2, y1});
      zones[i].second(Region{za, zb, y0, y1, above});
      x = xe;
    }
    if (above) {
      cut(m_, true, kCy1, kCy1 + kInt, 0, m_.width_m, openings_);
    } else {
      cut(m_, true, kCy0 - kInt, kCy0, 0, m_.width_m, openings_);
    }
  }

  // Rooms of about room_w along the corridor, each with a 0.9 m door near its left partition.
  ZoneFn offices(double room_w) {
    return [this, room_w](const Region& r) {
      const int n = std::max(1, int(std::lround(r.w() / room_w)));
      const double w = r.w() / n;
      for (int k = 0; k < n; ++k) {
        const double a = r.x0 + k * w;
        if (k > 0) m_.walls.push_back({a - kInt / 2, r.y0, a + kInt / 2, r.y1});
        const double d0 = w > 2.0 ? a + 0.35 : a + (w - kOfficeDoor) / 2;
        openings_.push_back({d0, d0 + kOfficeDoor});
      }
    };
  }

  struct HallOpts {
    int pillars_x = 0, pillars_y = 0;
    double pillar_size = 0.5;
    bool round_pillars = false;
    int openings = 2;
    double opening_w = 2.4;
    std::vector<core::Vec2> lifts;  // lower-left corners of lift shafts inside the hall
    std::function<void(const Region&)> extra;
  };

  // An open hall: wide openings to the corridor, a grid of pillars, optional lift shafts.
  ZoneFn hall(HallOpts o) {
    return [this, o](const Region& r) {
      add_openings(r, o.openings, o.opening_w);
      for (core::Vec2 l : o.lifts) lift(r, l);
      if (o.extra) o.extra(r);
      grid_of(r, o.pillars_x, o.pillars_y, 2.0, [&](core::Vec2 c) {
        for (core::Vec2 l : o.lifts) {
          if (c.x > l.x - 1.5 && c.x < l.x + kLiftSide + 1.5 && c.y > l.y - 1.5 &&
              c.y < l.y + kLiftSide + 1.5)
            return;
        }
        const double s = o.pillar_size / 2;
        if (o.round_pillars) {
          m_.curved.push_back(circle(c, s));
        } else {
          m_.walls.push_back({c.x - s, c.y - s, c.x + s, c.y + s});
        }
      });
    };
  }

  // A cafeteria: round tables on a grid.
  ZoneFn tables(double spacing, double radius) {
    return [this, spacing, radius](const Region& r) {
      add_openings(r, 2, 2.0);
      const int nx = std::max(1, int((r.w() - 3.0) / spacing) + 1);
      const int ny = std::max(1, int((r.h() - 3.0) / spacing) + 1);
      grid_of(r, nx, ny, 1.5, [&](core::Vec2 c) { m_.curved.push_back(circle(c, radius)); });
    };
  }

  // A library: free-standing shelves perpendicular to the corridor, aisles 1.35 m.
  ZoneFn shelves(double length) {
    return [this, length](const Region& r) {
      add_openings(r, 2, 3.0);
      const double pitch = 1.8, depth = 0.45;
      const double ya = r.above ? r.y0 + 2.5 : r.y1 - 2.5 - length;
      for (double x = r.x0 + 1.8; x + depth < r.x1 - 1.8; x += pitch) {
        m_.walls.push_back({x, ya, x + depth, ya + length});
      }
    };
  }

  enum class Lecture { RoundRoom, Fan, SmallRound };
  ZoneFn lecture(Lecture style) {
    return [this, style](const Region& r) {
      add_openings(r, 2, 1.6);
      const double facing = r.above ? -kPi / 2 : kPi / 2;  // towards the corridor
      if (style == Lecture::Fan) {
        // Tiered seating as concentric curved barriers around the lectern near the corridor.
        const core::Vec2 focus{r.cx(), r.above ? r.y0 + 2.4 : r.y1 - 2.4};
        const double a0 = r.above ? 0.22 * kPi : -0.78 * kPi;
        for (double rad : {5.0, 8.0, 11.0, 14.0}) {
          m_.curved.push_back(arc_band(focus, rad, rad + 0.25, a0, a0 + 0.56 * kPi));
        }
        return;
      }
      // A round lecture room with its door facing the corridor, and two curved screens.
      const double ro = style == Lecture::SmallRound ? 5.0 : 7.0;
      const core::Vec2 c{r.cx(), r.cy() + (r.above ? 1.0 : -1.0)};
      const double half = std::asin(1.2 / (ro - 0.2));
      m_.curved.push_back(arc_band(c, ro - 0.2, ro, facing + half, facing + 2 * kPi - half));
      const double rs = ro + 2.8;
      m_.curved.push_back(arc_band(c, rs, rs + 0.2, 0.12 * kPi, 0.38 * kPi));
      m_.curved.push_back(arc_band(c, rs, rs + 0.2, 0.62 * kPi, 0.88 * kPi));
    };
  }

  // A lift shaft (walls 0.2 m) with its 1.0 m door towards the corridor, and the portal
  // segment across the door's outer face.
  void lift(const Region& r, core::Vec2 ll) {
    if (ll.x < r.x0 + 1.0 || ll.x + kLiftSide > r.x1 - 1.0 || ll.y < r.y0 + 1.0 ||
        ll.y + kLiftSide > r.y1 - 1.0)
      core::fail("campus-gen: lift at (", ll.x, ", ", ll.y, ") does not fit its zone");
    const double t = 0.2, s = kLiftSide;
    const Span door{ll.x + 0.6, ll.x + 1.6};
    if (r.above) {
      cut(m_, true, ll.y, ll.y + t, ll.x, ll.x + s, {door});
      m_.walls.push_back({ll.x, ll.y + s - t, ll.x + s, ll.y + s});
      lift_doors_.push_back({{door.a, ll.y}, {door.b, ll.y}});
    } else {
      cut(m_, true, ll.y + s - t, ll.y + s, ll.x, ll.x + s, {door});
      m_.walls.push_back({ll.x, ll.y, ll.x + s, ll.y + t});
      lift_doors_.push_back({{door.a, ll.y + s}, {door.b, ll.y + s}});
    }
    m_.walls.push_back({ll.x, ll.y, ll.x + t, ll.y + s});
    m_.walls.push_back({ll.x + s - t, ll.y, ll.x + s, ll.y + s});
  }

  const std::vector<std::pair<core::Vec2, core::Vec2>>& lift_doors() const { return lift_doors_; }

 private:
  void add_openings(const Region& r, int n, double w) {
    for (int k = 0; k < n; ++k) {
      const double c = r.x0 + r.w() * (k + 0.5) / n;
      openings_.push_back({c - w / 2, c + w / 2});
    }
  }
  void grid_of(const Region& r, int nx, int ny, double margin,
               const std::function<void(core::Vec2)>& f) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double fx = nx == 1 ? 0.5 : double(i) / (nx - 1);
        const double fy = ny == 1 ? 0.5 : double(j) / (ny - 1);
        f({r.x0 + margin + fx * (r.w() - 2 * margin), r.y0 + margin + fy * (r.h() - 2 * margin)});
      }
    }
  }

  ModuleDesign& m_;
  std::vector<Span> openings_;
  std::vector<std::pair<core::Vec2, core::Vec2>> lift_doors_;
};

struct Footprint {
  double w, h;
};
// Five footprints, west to east; each floor repeats them (the modules stack).
constexpr Footprint kColumns[5] = {
    {40.0, 30.0}, {49.5, 20.0}, {45.0, 45.0}, {30.0, 30.0}, {35.0, 40.0}};
// Lift shafts (lower-left corner, geometry frame) in columns 2 and 4, identical on every floor.
constexpr core::Vec2 kLift2{38.0, 13.5};
constexpr core::Vec2 kLift4{30.0, 13.5};

}  // namespace

CampusDesign make_campus() {
  CampusDesign c;
  c.name = "campus";
  const char* names[15] = {"Entrance hall",  "Office wing",
                           "Lecture centre", "Cafeteria",
                           "Library",        "Gallery",
                           "Seminar wing",   "Lecture centre, upper level",
                           "Study area",     "Library, upper level",
                           "Administration", "Research offices",
                           "Meeting rooms",  "Laboratories",
                           "Studio"};
  std::vector<std::vector<std::pair<core::Vec2, core::Vec2>>> lifts(15);
  double offset_x[5];
  offset_x[0] = 0;
  for (int j = 1; j < 5; ++j) offset_x[j] = offset_x[j - 1] + kColumns[j - 1].w;

  using L = Builder::Lecture;
  for (int id = 0; id < 15; ++id) {
    const int floor = id / 5, col = id % 5;
    ModuleDesign m;
    m.id = id;
    m.name = names[id];
    m.floor = floor;
    m.width_m = kColumns[col].w;
    m.height_m = kColumns[col].h;
    m.building_offset_m = {offset_x[col], 0.0};
    // The "CAD exports" of different modules were made differently.
    m.form = id % 2 == 0 ? CsvForm::Keyed : CsvForm::Plain;
    m.csv_units = floor == 0 ? "m" : floor == 1 ? "mm" : "cm";
    m.csv_header = id % 3 != 1;
    m.csv_z = id % 4 == 1 || id % 4 == 2;
    m.repeat_first = id % 3 == 0;
    const int margins[4][4] = {
        {60, 40, 90, 55}, {120, 75, 45, 140}, {35, 110, 150, 80}, {200, 60, 70, 30}};
    for (int k = 0; k < 4; ++k) m.margin_px[k] = margins[id % 4][k];

    Builder b(m, col > 0, col < 4);
    Builder::HallOpts h;
    switch (id) {
      case 0: {
        b.side(false, {{1.0, b.offices(4.5)}});
        h.pillars_x = 5;
        h.pillars_y = 3;
        h.openings = 3;
        h.opening_w = 3.0;
        h.extra = [&m](const Region& r) {
          // The reception desk: a curved counter facing the corridor.
          const core::Vec2 desk{r.cx(), r.y0 + 2.0};
          m.curved.push_back(arc_band(desk, 2.4, 2.9, 0.15 * kPi, 0.85 * kPi));
          m.curved.push_back(circle({r.x0 + 6.4, r.y0 + 3.0}, 0.3));
          m.curved.push_back(circle({r.x1 - 6.4, r.y0 + 3.0}, 0.3));
        };
        b.side(true, {{1.0, b.hall(h)}});
        break;
      }
      case 1: {
        b.side(false, {{1.0, b.offices(3.5)}});
        b.side(true, {{0.7, b.offices(3.0)}, {0.3, b.tables(2.2, 0.45)}});
        break;
      }
      case 2:
      case 7:
      case 12: {
        if (id == 7) {
          b.side(false, {{0.6, b.offices(4.0)}, {0.4, b.tables(2.4, 0.5)}});
        } else {
          Builder::HallOpts foyer;
          foyer.pillars_x = 2;
          foyer.pillars_y = 1;
          foyer.round_pillars = true;
          foyer.pillar_size = 0.7;
          b.side(false, {{0.6, b.offices(id == 2 ? 4.5 : 5.0)}, {0.4, b.hall(foyer)}});
        }
        h.lifts = {kLift2};
        h.pillars_x = 2;
        h.pillars_y = 4;
        const L style = id == 2 ? L::RoundRoom : id == 7 ? L::Fan : L::SmallRound;
        b.side(true, {{0.62, b.lecture(style)}, {0.38, b.hall(h)}});
        break;
      }
      case 3:
        b.side(false, {{1.0, b.offices(5.0)}});
        b.side(true, {{1.0, b.tables(2.5, 0.6)}});
        break;
      case 4:
      case 9: {
        if (id == 4) {
          Builder::HallOpts reading;
          reading.openings = 1;
          reading.opening_w = 1.6;
          b.side(false, {{0.5, b.offices(3.5)}, {0.5, b.hall(reading)}});
        } else {
          b.side(false, {{1.0, b.offices(3.5)}});
        }
        h.lifts = {kLift4};
        b.side(true, {{0.7, b.shelves(id == 4 ? 20.0 : 16.0)}, {0.3, b.hall(h)}});
        break;
      }
      case 5: {
        b.side(false, {{1.0, b.offices(4.0)}});
        h.pillars_x = 6;
        h.pillars_y = 2;
        h.round_pillars = true;
        h.pillar_size = 0.6;
        h.openings = 3;
        h.extra = [&m](const Region& r) {
          // The atrium void over the entrance hall, behind a railing.
          m.walls.push_back({r.cx() - 7.0, r.cy() - 3.5, r.cx() + 7.0, r.cy() + 3.5});
        };
        b.side(true, {{1.0, b.hall(h)}});
        break;
      }
      case 6:
        b.side(false, {{1.0, b.offices(6.5)}});
        b.side(true, {{1.0, b.offices(4.0)}});
        break;
      case 8: {
        Builder::HallOpts study;
        study.pillars_x = 4;
        study.pillars_y = 1;
        study.round_pillars = true;
        b.side(false, {{1.0, b.hall(study)}});
        b.side(true, {{0.6, b.tables(3.0, 0.7)}, {0.4, b.offices(3.0)}});
        break;
      }
      case 10: {
        b.side(false, {{1.0, b.offices(3.2)}});
        h.pillars_x = 3;
        h.pillars_y = 3;
        h.round_pillars = true;
        b.side(true, {{0.5, b.offices(4.5)}, {0.5, b.hall(h)}});
        break;
      }
      case 11:
        b.side(false, {{1.0, b.offices(3.0)}});
        b.side(true, {{1.0, b.offices(3.0)}});
        break;
      case 13: {
        b.side(false, {{1.0, b.offices(7.5)}});
        h.pillars_x = 2;
        h.pillars_y = 2;
        b.side(true, {{0.5, b.offices(6.0)}, {0.5, b.hall(h)}});
        break;
      }
      case 14: {
        b.side(false, {{1.0, b.tables(2.6, 0.5)}});
        Builder::HallOpts studio;
        studio.pillars_x = 4;
        studio.pillars_y = 4;
        studio.round_pillars = true;
        studio.pillar_size = 0.8;
        studio.openings = 3;
        h.lifts = {kLift4};
        b.side(true, {{0.7, b.hall(studio)}, {0.3, b.hall(h)}});
        break;
      }
      default:
        core::fail("campus-gen: no design for module ", id);
    }
    lifts[std::size_t(id)] = b.lift_doors();
    c.modules.push_back(std::move(m));
  }

  auto portal_id = [](char kind, int a, int b) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%c%02d-%02d", kind, a, b);
    return std::string(buf);
  };
  for (int floor = 0; floor < 3; ++floor) {
    for (int col = 0; col + 1 < 5; ++col) {
      const int a = floor * 5 + col, b = a + 1;
      const double w = kColumns[col].w;
      c.portals.push_back({portal_id('d', a, b),
                           "door",
                           a,
                           b,
                           {w, kDoorY0},
                           {w, kDoorY1},
                           {0.0, kDoorY0},
                           {0.0, kDoorY1}});
    }
  }
  for (int col : {2, 4}) {
    for (int floor = 0; floor + 1 < 3; ++floor) {
      const int a = floor * 5 + col, b = a + 5;
      const auto& da = lifts[std::size_t(a)].at(0);
      const auto& db = lifts[std::size_t(b)].at(0);
      c.portals.push_back(
          {portal_id('l', a, b), "lift", a, b, da.first, da.second, db.first, db.second});
    }
  }
  return c;
}

CampusDesign make_tiny() {
  // Two rooms, 4 m x 3 m and 3 m x 3 m, with a 1.0 m door between them; module 1 has a round
  // pillar and is exported in the keyed form with arcs, in millimetres.
  CampusDesign c;
  c.name = "tiny";
  for (int id = 0; id < 2; ++id) {
    ModuleDesign m;
    m.id = id;
    m.name = id == 0 ? "West room" : "East room";
    m.width_m = id == 0 ? 4.0 : 3.0;
    m.height_m = 3.0;
    m.building_offset_m = {id == 0 ? 0.0 : 4.0, 0.0};
    m.form = id == 0 ? CsvForm::Plain : CsvForm::Keyed;
    m.csv_units = id == 0 ? "m" : "mm";
    m.repeat_first = id == 0;
    for (int& px : m.margin_px) px = 20 + 7 * id;
    const double W = m.width_m, H = m.height_m;
    std::vector<Span> door{{1.0, 2.0}};
    cut(m, true, 0, kExt, 0, W, {});
    cut(m, true, H - kExt, H, 0, W, {});
    cut(m, false, 0, kExt, 0, H, id == 1 ? door : std::vector<Span>{});
    cut(m, false, W - kExt, W, 0, H, id == 0 ? door : std::vector<Span>{});
    if (id == 0) {
      m.walls.push_back({1.8, 1.9, 2.2, 2.3});  // a square pillar
    } else {
      m.curved.push_back(circle({1.8, 1.4}, 0.25));
    }
    m.seeds.push_back({id == 0 ? 1.0 : 2.2, 0.8});
    c.modules.push_back(std::move(m));
  }
  c.portals.push_back({"d00-01", "door", 0, 1, {4.0, 1.0}, {4.0, 2.0}, {0.0, 1.0}, {0.0, 2.0}});
  return c;
}

CampusDesign make_lift() {
  // The robot tests' building: the tiny fixture's west room (module 0) through a 1.0 m door
  // into a lift lobby (module 1, floor 0) with a lift shaft as the campus draws them (2.2 m
  // square, 0.2 m walls, a 1.0 m door in its lower wall), stacked over an upper room (module 2,
  // floor 1) with the same shaft at the same place: door 0-1 and lift 1-2, the two hand-overs
  // a route can hold.
  CampusDesign c;
  c.name = "lift";
  const double kShaftX = 0.9, kShaftY = 2.2;  // the shaft's lower-left corner (geometry frame)
  for (int id = 0; id < 3; ++id) {
    ModuleDesign m;
    m.id = id;
    static const char* const kNames[] = {"West room", "Lift lobby", "Upper room"};
    m.name.assign(kNames[id]);
    m.floor = id == 2 ? 1 : 0;
    m.width_m = 4.0;
    m.height_m = id == 0 ? 3.0 : 4.7;
    m.building_offset_m = {id == 0 ? 0.0 : 4.0, 0.0};
    for (int& px : m.margin_px) px = 20;
    const double W = m.width_m, H = m.height_m;
    const std::vector<Span> door{{1.0, 2.0}};
    cut(m, true, 0, kExt, 0, W, {});
    cut(m, true, H - kExt, H, 0, W, {});
    cut(m, false, 0, kExt, 0, H, id == 1 ? door : std::vector<Span>{});
    cut(m, false, W - kExt, W, 0, H, id == 0 ? door : std::vector<Span>{});
    if (id == 0) {
      m.walls.push_back({1.8, 1.9, 2.2, 2.3});  // a square pillar, as in the tiny fixture
      m.seeds.push_back({1.0, 0.8});
    } else {
      const double t = 0.2, side = kLiftSide;
      cut(m, true, kShaftY, kShaftY + t, kShaftX, kShaftX + side,
          {{kShaftX + 0.6, kShaftX + 1.6}});
      m.walls.push_back({kShaftX, kShaftY + side - t, kShaftX + side, kShaftY + side});
      m.walls.push_back({kShaftX, kShaftY, kShaftX + t, kShaftY + side});
      m.walls.push_back({kShaftX + side - t, kShaftY, kShaftX + side, kShaftY + side});
      if (id == 2) m.curved.push_back(circle({2.8, 1.2}, 0.2));  // a round pillar upstairs
      m.seeds.push_back({3.3, 1.0});
    }
    c.modules.push_back(std::move(m));
  }
  c.portals.push_back({"d00-01", "door", 0, 1, {4.0, 1.0}, {4.0, 2.0}, {0.0, 1.0}, {0.0, 2.0}});
  const core::Vec2 la{kShaftX + 0.6, kShaftY}, lb{kShaftX + 1.6, kShaftY};
  c.portals.push_back({"l01-02", "lift", 1, 2, la, lb, la, lb});
  return c;
}

}  // namespace floorcast::campus
