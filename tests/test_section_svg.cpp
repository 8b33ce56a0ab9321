// section_svg: the mirrored side view is well-formed SVG holding exactly the live geometry, with
// legend, time and scale, never a "nan", and written atomically.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "installed_tools.hpp"
#include "scene_io.hpp"
#include "section_svg.hpp"
#include "solver.hpp"

namespace fs = std::filesystem;
using hvi::SectionView;

namespace {

// A projectile of two quads (the second converted) above a target of two quads, and three
// particles; coordinates in mm here, metres in the view.
struct SmallSection {
  std::vector<double> r = {0, 1, 2, 0, 1, 2, 0, 2, 4, 0, 2, 4};
  std::vector<double> z = {1, 1, 1, 2, 2, 2, -1, -1, -1, 0, 0, 0};
  std::vector<int> connectivity = {0, 1, 4, 3, 1, 2, 5, 4, 6, 7, 10, 9, 7, 8, 11, 10};
  std::vector<std::uint8_t> alive = {1, 0, 1, 1};
  std::vector<int> part = {0, 0, 1, 1};
  std::vector<double> particle_r = {1.5, 1.2, 3.0};
  std::vector<double> particle_z = {1.5, 0.6, 0.5};
  std::vector<double> particle_radius = {0.25, 0.2, 0.3};
  std::vector<int> particle_part = {0, 0, 1};

  SmallSection() {
    for (auto* v : {&r, &z, &particle_r, &particle_z, &particle_radius})
      for (double& x : *v) x *= 1e-3;
  }
  SectionView view() const {
    SectionView v;
    v.time_us = 7.3;
    v.title = "Piekutowski 4-1360 <t/D = 0.049 & V = 6.62 km/s>";
    v.part_names = {"projectile", "target"};
    v.num_nodes = static_cast<int>(r.size());
    v.r = r.data();
    v.z = z.data();
    v.num_elems = 4;
    v.connectivity = connectivity.data();
    v.alive = alive.data();
    v.elem_part = part.data();
    v.num_particles = 3;
    v.particle_r = particle_r.data();
    v.particle_z = particle_z.data();
    v.particle_radius = particle_radius.data();
    v.particle_part = particle_part.data();
    return v;
  }
};

int count_of(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// The drawn half of the section: the group the <use> mirrors.
std::string half_of(const std::string& svg) {
  const auto begin = svg.find("<g id=\"section-half\">");
  const auto end = svg.find("<use ", begin);
  if (begin == std::string::npos || end == std::string::npos) return "";
  return svg.substr(begin, end - begin);
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class SectionSvgTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "hvi_section_svg_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  // Basic checks always; the full XML parse where xmllint is installed.
  void expect_well_formed(const fs::path& file) const {
    const std::string text = read_text(file);
    EXPECT_EQ(text.rfind("<?xml", 0), 0u);
    EXPECT_NE(text.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
    EXPECT_EQ(count_of(text, "<svg"), 1);
    EXPECT_EQ(count_of(text, "</svg>"), 1);
    EXPECT_EQ(count_of(text, "<g"), count_of(text, "</g>"));
    if (have_tool("xmllint")) {
      EXPECT_EQ(std::system(("xmllint --noout " + file.string()).c_str()), 0) << file;
    }
  }
  fs::path dir_;
};

TEST_F(SectionSvgTest, MirroredLiveGeometryLegendAndTime) {
  const SmallSection section;
  const fs::path file = dir_ / "section.svg";
  hvi::write_section_svg(section.view(), file.string());
  expect_well_formed(file);
  const std::string svg = read_text(file);
  EXPECT_EQ(svg, hvi::section_svg(section.view()));

  // Three live quads and three particles, drawn once and mirrored once: 2 x each on the page.
  const std::string half = half_of(svg);
  EXPECT_EQ(count_of(half, "<polygon "), 3);
  EXPECT_EQ(count_of(svg, "<polygon "), 3);
  EXPECT_EQ(count_of(half, "<circle "), 3);
  EXPECT_EQ(count_of(svg, "<use xlink:href=\"#section-half\" transform=\"scale(-1 1)\"/>"), 1);
  EXPECT_NE(half.find("points=\"0,1 1,1 1,2 0,2\""), std::string::npos) << "projectile quad, mm";
  EXPECT_NE(half.find("points=\"2,-1 4,-1 4,0 2,0\""), std::string::npos) << "target quad, mm";
  EXPECT_EQ(half.find("points=\"1,1 2,1 2,2 1,2\""), std::string::npos) << "the dead quad";
  EXPECT_NE(half.find("<circle cx=\"3\" cy=\"0.5\" r=\"0.3\"/>"), std::string::npos);

  // One style per part and kind, none per shape; projectile blue, target orange.
  EXPECT_EQ(count_of(half, "<g class=\"elements part-0\" fill=\"#3b6ea8\""), 1);
  EXPECT_EQ(count_of(half, "<g class=\"elements part-1\" fill=\"#e87d1e\""), 1);
  EXPECT_EQ(count_of(half, "<g class=\"particles part-0\" fill=\"#3b6ea8\""), 1);
  EXPECT_EQ(count_of(half, "<g class=\"particles part-1\" fill=\"#e87d1e\""), 1);
  EXPECT_EQ(count_of(half, "<polygon points=\""), 3) << "no style attributes on a polygon";
  EXPECT_EQ(count_of(half, "fill="), 4);

  EXPECT_NE(svg.find(">projectile</text>"), std::string::npos);
  EXPECT_NE(svg.find(">target</text>"), std::string::npos);
  EXPECT_NE(svg.find(">1 elements, 2 particles</text>"), std::string::npos);
  EXPECT_NE(svg.find("element (filled quad)"), std::string::npos);
  EXPECT_NE(svg.find("particle (dark outline)"), std::string::npos);
  EXPECT_NE(svg.find("t = 7.3 \u00b5s after impact"), std::string::npos);
  EXPECT_NE(svg.find("&lt;t/D = 0.049 &amp; V = 6.62 km/s&gt;"), std::string::npos);
  EXPECT_NE(svg.find(" mm</text>"), std::string::npos) << "scale bar";
  // Ticks both sides of the axis: the box spans -r_max .. r_max.
  EXPECT_NE(svg.find(">-4</text>"), std::string::npos);
  EXPECT_NE(svg.find(">4</text>"), std::string::npos);
  EXPECT_EQ(lower(svg).find("nan"), std::string::npos);
  EXPECT_EQ(lower(svg).find("inf"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "section.svg.tmp"));
}

TEST_F(SectionSvgTest, NonFiniteCoordinatesAreLeftOutAndCounted) {
  SmallSection section;
  section.r[4] = std::numeric_limits<double>::quiet_NaN();  // a node of the live projectile quad
  section.particle_radius[1] = std::numeric_limits<double>::infinity();
  section.particle_z[2] = -1e300;  // finite, but no place to put it
  SectionView view = section.view();
  view.time_us = std::numeric_limits<double>::quiet_NaN();
  const fs::path file = dir_ / "broken.svg";
  hvi::write_section_svg(view, file.string());
  expect_well_formed(file);
  const std::string svg = read_text(file);
  const std::string half = half_of(svg);
  EXPECT_EQ(count_of(half, "<polygon "), 2);
  EXPECT_EQ(count_of(half, "<circle "), 1);
  EXPECT_NE(svg.find(">1 elements, 2 particles</text>"), std::string::npos);
  EXPECT_EQ(svg.find("t = "), std::string::npos) << "no time when it is not finite";
  EXPECT_EQ(lower(svg).find("nan"), std::string::npos);
  EXPECT_EQ(lower(svg).find("inf"), std::string::npos);
}

TEST_F(SectionSvgTest, TimesBeforeAndAtImpact) {
  const SmallSection section;
  SectionView view = section.view();
  view.time_us = -3.4;
  EXPECT_NE(hvi::section_svg(view).find("t = 3.4 \u00b5s before impact"), std::string::npos);
  view.time_us = 0;
  EXPECT_NE(hvi::section_svg(view).find("t = 0 \u00b5s (impact)"), std::string::npos);
  view.time_us = 0.25;
  EXPECT_NE(hvi::section_svg(view).find("t = 0.25 \u00b5s after impact"), std::string::npos);
}

TEST_F(SectionSvgTest, EmptyViewIsAValidPicture) {
  SectionView view;
  view.title = "nothing yet";
  const fs::path file = dir_ / "empty.svg";
  hvi::write_section_svg(view, file.string());
  expect_well_formed(file);
  const std::string svg = read_text(file);
  EXPECT_EQ(count_of(svg, "<polygon"), 0);
  EXPECT_EQ(count_of(half_of(svg), "<circle"), 0);
}

TEST_F(SectionSvgTest, ErrorsNameThePathAndLeaveNothing) {
  const SmallSection section;
  const fs::path missing = dir_ / "no_such_dir" / "section.svg";
  try {
    hvi::write_section_svg(section.view(), missing.string());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }

  SmallSection bad;
  bad.connectivity[5] = 99;
  const fs::path file = dir_ / "bad.svg";
  try {
    hvi::write_section_svg(bad.view(), file.string());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("names node 99"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

// A debris-cloud-sized picture: 100k elements and 50k particles stay near 100 bytes each.
TEST_F(SectionSvgTest, SizeForAHundredThousandElements) {
  const int cols = 400, rows = 250;  // 0.2 mm quads over 80 x 50 mm
  std::vector<double> r, z;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) {
      r.push_back(0.2e-3 * i);
      z.push_back(-0.2e-3 * j);
    }
  std::vector<int> connectivity, part;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const int n = j * (cols + 1) + i;
      connectivity.insert(connectivity.end(), {n, n + 1, n + cols + 2, n + cols + 1});
      part.push_back(j < 50 ? 0 : 1 + j % 2);
    }
  const int particles = 50000;
  std::vector<double> pr(particles), pz(particles), radius(particles, 0.12e-3);
  std::vector<int> ppart(particles);
  for (int i = 0; i < particles; ++i) {  // a cloud ahead of the plate
    pr[i] = 40e-3 * std::sqrt((i + 0.5) / particles);
    pz[i] = -55e-3 - 30e-3 * std::fmod(i * 0.618034, 1.0);
    ppart[i] = i % 3 == 0 ? 1 : 0;
  }
  SectionView view;
  view.time_us = 20.3;
  view.title = "size check";
  view.part_names = {"projectile", "bumper", "rear wall"};
  view.num_nodes = static_cast<int>(r.size());
  view.r = r.data();
  view.z = z.data();
  view.num_elems = cols * rows;
  view.connectivity = connectivity.data();
  view.elem_part = part.data();
  view.num_particles = particles;
  view.particle_r = pr.data();
  view.particle_z = pz.data();
  view.particle_radius = radius.data();
  view.particle_part = ppart.data();

  const auto start = std::chrono::steady_clock::now();
  const fs::path file = dir_ / "big.svg";
  hvi::write_section_svg(view, file.string());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto bytes = fs::file_size(file);
  std::cout << "100k elements + 50k particles: " << bytes / 1e6 << " MB in " << seconds << " s\n";
  EXPECT_LT(bytes, 12'000'000u);
  const std::string svg = read_text(file);
  EXPECT_EQ(count_of(svg, "<polygon "), cols * rows);
  EXPECT_EQ(count_of(half_of(svg), "<circle "), particles);
  if (have_tool("xmllint")) {
    EXPECT_EQ(std::system(("xmllint --noout --huge " + file.string()).c_str()), 0);
  }
}

// RunOptions::final_picture_path: the final state's section, written at the end of a run whose
// scene asks for no pictures (the server's pictures of stored runs, whose output settings are part of
// their key); a path that cannot be written is a warning, and the run's result is unchanged.
TEST(FinalPicture, ARunWritesItsFinalSectionWhenAskedWhateverTheScenesOutput) {
  const fs::path dir = fs::temp_directory_path() / ("hvi_final_picture_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const hvi::Scene scene =
      hvi::load_scene(std::string(HVI_SOURCE_DIR) + "/configs/scenes/monolithic.json",
                      {"mesh.size_mm=1", "projectile.diameter_mm=2", "output.pictures=false", "output.hdf5=false"});
  const hvi::RunResult plain = hvi::run(scene);
  hvi::RunOptions options;
  options.final_picture_path = (dir / "final.svg").string();
  const hvi::RunResult pictured = hvi::run(scene, options);
  ASSERT_EQ(pictured.status, hvi::RunStatus::ok) << pictured.error;
  EXPECT_EQ(pictured.outcome, plain.outcome);
  EXPECT_EQ(pictured.steps, plain.steps);
  std::ifstream in(options.final_picture_path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().rfind("<?xml", 0), 0u) << text.str().substr(0, 200);
  EXPECT_NE(text.str().find("<svg"), std::string::npos);
  EXPECT_EQ(text.str().find("nan"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1) << "only the picture";

  options.final_picture_path = (dir / "no_such_folder" / "final.svg").string();
  const hvi::RunResult unwritable = hvi::run(scene, options);
  EXPECT_EQ(unwritable.status, hvi::RunStatus::ok);
  EXPECT_EQ(unwritable.outcome, plain.outcome);
  EXPECT_TRUE(std::any_of(unwritable.warnings.begin(), unwritable.warnings.end(),
                          [](const std::string& w) { return w.find("final picture not written") == 0; }));
  fs::remove_all(dir);
}

}  // namespace
