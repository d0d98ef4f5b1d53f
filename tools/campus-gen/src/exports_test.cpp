#include "exports.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <sstream>

namespace floorcast::campus {
namespace {

TEST(Campus, EveryModuleValidates) {
  const CampusDesign c = make_campus();
  ASSERT_EQ(c.modules.size(), 15u);
  for (const ModuleDesign& m : c.modules) {
    EXPECT_NO_THROW(validate(m, plan_of(m))) << m.id;
  }
  EXPECT_EQ(c.portals.size(), 16u);
}

TEST(Campus, PortalsMakeARouteFromZeroToFourteen) {
  const CampusDesign c = make_campus();
  std::vector<int> reached{0};
  for (std::size_t k = 0; k < reached.size(); ++k) {
    for (const PortalDesign& p : c.portals) {
      for (auto [a, b] : {std::pair{p.from, p.to}, std::pair{p.to, p.from}}) {
        if (a == reached[k] && std::find(reached.begin(), reached.end(), b) == reached.end())
          reached.push_back(b);
      }
    }
  }
  EXPECT_EQ(reached.size(), 15u);
}

TEST(Campus, DoorsJoinTheSameBuildingPoint) {
  const CampusDesign c = make_campus();
  for (const PortalDesign& p : c.portals) {
    const ModuleDesign& a = c.modules[std::size_t(p.from)];
    const ModuleDesign& b = c.modules[std::size_t(p.to)];
    EXPECT_NEAR(norm((a.building_offset_m + p.from_a) - (b.building_offset_m + p.to_a)), 0.0, 1e-9)
        << p.id;
    EXPECT_NEAR(norm((a.building_offset_m + p.from_b) - (b.building_offset_m + p.to_b)), 0.0, 1e-9)
        << p.id;
  }
}

TEST(Print, DrawingExtentStartsAtTheMarginsToThePixel) {
  const CampusDesign c = make_tiny();
  for (const ModuleDesign& m : c.modules) {
    Rng rng(1);
    PrintStyle clean;
    clean.stray_marks_min = clean.stray_marks_max = 0;
    const cv::Mat img = render_print(m, plan_of(m), rng, clean);
    cv::Mat dark;
    cv::threshold(img, dark, 127, 255, cv::THRESH_BINARY_INV);
    const cv::Rect box = cv::boundingRect(dark);
    EXPECT_EQ(box.x, m.margin_px[0]);
    EXPECT_EQ(box.y, m.margin_px[1]);
    EXPECT_EQ(box.size(), drawing_size(m));
  }
}

TEST(Print, IsDeterministic) {
  const ModuleDesign m = make_campus().modules[3];
  Rng a(7), b(7), d(8);
  const RectilinearPlan plan = plan_of(m);
  const cv::Mat x = render_print(m, plan, a), y = render_print(m, plan, b),
                z = render_print(m, plan, d);
  EXPECT_EQ(cv::countNonZero(x != y), 0);
  EXPECT_GT(cv::countNonZero(x != z), 0);  // the seed moves the stray marks
}

TEST(Csv, KeyedFormCarriesBulgesAndClosesRings) {
  const ModuleDesign m = make_tiny().modules[1];
  ASSERT_EQ(m.form, CsvForm::Keyed);
  std::istringstream in(walls_csv(m));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "polyline,x,y,bulge");
  int arcs = 0, rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    const double bulge = std::stod(line.substr(line.rfind(',') + 1));
    if (bulge != 0.0) {
      EXPECT_NEAR(bulge, 0.41421356, 1e-8);  // tan(22.5 deg): quarter arcs of the pillar
      ++arcs;
    }
  }
  EXPECT_EQ(arcs, 4);
  // Every wall piece and the pillar: four corners and the repeated closing vertex each.
  EXPECT_EQ(rows, int(m.walls.size() + m.curved.size()) * 5);
}

TEST(Csv, PlainFormSeparatesRingsByBlankLines) {
  const ModuleDesign m = make_tiny().modules[0];
  const std::string csv = walls_csv(m);
  // The first wall (the south exterior wall, 4 m x 0.3 m) in the map frame, its first corner
  // repeated (this export closes rings explicitly), then a blank line before the next ring.
  EXPECT_EQ(csv.rfind("X,Y\n0.01,0.01\n4.01,0.01\n4.01,0.31\n0.01,0.31\n0.01,0.01\n\n", 0), 0u);
}

TEST(Wav, HeaderMatchesTheSamples) {
  const std::string w = wav_notes({{440, 0, 0.5}}, 8000);
  ASSERT_EQ(w.size(), 44u + 8000u);
  EXPECT_EQ(w.substr(0, 4), "RIFF");
  EXPECT_EQ(w.substr(8, 8), "WAVEfmt ");
  EXPECT_EQ(w.substr(36, 4), "data");
  EXPECT_EQ(sound_cues().size(), 5u);
}

TEST(Yaml, NamesEveryModuleAndPortal) {
  const std::string y = building_yaml(make_campus());
  EXPECT_NE(y.find("plan: modules/14/plan.png"), std::string::npos);
  EXPECT_NE(y.find("id: l02-07"), std::string::npos);
  EXPECT_NE(y.find("id: d13-14"), std::string::npos);
}

}  // namespace
}  // namespace floorcast::campus
