// The decision graph outputs: an SVG scatter plot and a CSV table.
#include "adaseg/colours.hpp"
#include "adaseg/io/decision_graph.hpp"

#include "test_files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using adaseg::DecisionGraphData;
using testing::HasSubstr;
using testing::Not;
using testing::StartsWith;

namespace {

std::string test_dir() { return adaseg_test::fresh_test_dir("decision_graph"); }
using adaseg_test::read_bytes;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

std::string hex(const adaseg::Rgb& c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c[0], c[1], c[2]);
  return text;
}

// n points with random density and diversity; the seeds are the points 10 k.
DecisionGraphData random_graph(int n, int seeds) {
  DecisionGraphData g;
  g.density.resize(n);
  g.diversity.resize(n);
  g.score.resize(n);
  g.labels.resize(n);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.01, 1.0);
  for (int i = 0; i < n; ++i) {
    g.density[i] = 40.0 * unit(random);
    g.diversity[i] = 0.3 * unit(random);
    g.score[i] = std::log(g.density[i]) + std::log(g.diversity[i]);
    g.labels[i] = i % std::max(1, seeds);
  }
  for (int k = 0; k < seeds; ++k) g.segment_seeds.push_back(10 * k);
  return g;
}

}  // namespace

TEST(DecisionGraphSvg, HasAxesTitleAndOneColouredCirclePerSeed) {
  const std::string path = test_dir() + "/graph.svg";
  DecisionGraphData g = random_graph(500, 4);
  g.diversity[30] = HUGE_VAL;  // a seed with an infinite diversity stays on the plot
  adaseg::write_decision_graph_svg(path, g, "Maize <1> & co");
  const std::string svg = read_bytes(path);
  EXPECT_THAT(svg, StartsWith("<svg"));
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_THAT(svg, HasSubstr("\xCF\x81 (representativeness, Eq. 4)"));
  EXPECT_THAT(svg, HasSubstr("\xCE\xB4 (diversity, Eqs. 5\xE2\x80\x93" "6)"));
  EXPECT_THAT(svg, HasSubstr("Maize &lt;1&gt; &amp; co"));
  EXPECT_EQ(count(svg, "<circle"), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(count(svg, "fill=\"" + hex(adaseg::segment_colour(k)) + "\""), 1u) << k;
    EXPECT_THAT(svg, HasSubstr(">" + std::to_string(k) + "</text>"));
  }
  EXPECT_EQ(count(svg, "<g"), count(svg, "</g>"));
  EXPECT_EQ(count(svg, "<text"), count(svg, "</text>"));
  EXPECT_THAT(svg, Not(HasSubstr("nan")));
  EXPECT_THAT(svg, Not(HasSubstr("inf")));
  // Every ordinary point drawn once.
  EXPECT_EQ(count(svg, "h0.01"), 496u);
  // Seeds come after the ordinary points, so they are drawn on top.
  EXPECT_GT(svg.find("<circle"), svg.rfind("h0.01"));
  // Tick labels of a "nice" axis.
  EXPECT_THAT(svg, HasSubstr(">40</text>"));
  EXPECT_THAT(svg, HasSubstr(">0.3</text>"));
}

TEST(DecisionGraphSvg, LargeGraphsSampleOrdinaryPointsButKeepEverySeed) {
  const std::string dir = test_dir();
  const DecisionGraphData g = random_graph(250000, 40);
  adaseg::write_decision_graph_svg(dir + "/a.svg", g);
  adaseg::write_decision_graph_svg(dir + "/b.svg", g);
  const std::string svg = read_bytes(dir + "/a.svg");
  EXPECT_EQ(svg, read_bytes(dir + "/b.svg"));  // deterministic
  EXPECT_EQ(count(svg, "<circle"), 40u);
  EXPECT_THAT(svg, Not(HasSubstr(">39</text>")));  // more than 30 seeds: no numbers
  const std::size_t dots = count(svg, "h0.01");
  EXPECT_GT(dots, 190000u);
  EXPECT_LT(dots, 210000u);
  EXPECT_THAT(svg, HasSubstr("Decision graph"));
}

TEST(DecisionGraphCsv, OneLinePerPointAndAHeader) {
  const std::string path = test_dir() + "/graph.csv";
  const DecisionGraphData g = random_graph(123, 3);
  adaseg::write_decision_graph_csv(path, g);
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 124u);
  EXPECT_EQ(lines[0], "index,density,diversity,score,label,is_seed");
  EXPECT_THAT(lines[11], StartsWith("10,"));
  EXPECT_THAT(lines[11], testing::EndsWith(",1,1"));  // point 10: label 1, seed of segment 1
  EXPECT_THAT(lines[12], testing::EndsWith(",2,0"));
  // The numbers read back exactly.
  std::stringstream row(lines[5]);
  std::string field;
  std::getline(row, field, ',');
  std::getline(row, field, ',');
  EXPECT_EQ(std::stod(field), g.density[4]);
}

TEST(DecisionGraph, RefusesInconsistentDataAndLeavesNoFile) {
  const std::string dir = test_dir();
  DecisionGraphData g = random_graph(20, 2);
  g.diversity.resize(19);
  EXPECT_THROW(adaseg::write_decision_graph_svg(dir + "/a.svg", g), std::invalid_argument);
  EXPECT_THROW(adaseg::write_decision_graph_csv(dir + "/a.csv", g), std::invalid_argument);
  g = random_graph(20, 2);
  g.segment_seeds.push_back(20);
  EXPECT_THROW(adaseg::write_decision_graph_svg(dir + "/a.svg", g), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir));
  g = random_graph(20, 2);
  EXPECT_THROW(adaseg::write_decision_graph_svg(dir + "/missing/a.svg", g), std::runtime_error);
  EXPECT_THROW(adaseg::write_decision_graph_csv(dir + "/missing/a.csv", g), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir));
  adaseg::write_decision_graph_svg(dir + "/a.svg", g);
  adaseg::write_decision_graph_csv(dir + "/a.csv", g);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
}

TEST(DecisionGraph, HandlesEmptyAndDegenerateGraphs) {
  const std::string dir = test_dir();
  DecisionGraphData empty;
  adaseg::write_decision_graph_svg(dir + "/empty.svg", empty);
  adaseg::write_decision_graph_csv(dir + "/empty.csv", empty);
  EXPECT_THAT(read_bytes(dir + "/empty.svg"), StartsWith("<svg"));
  EXPECT_EQ(read_bytes(dir + "/empty.csv"), "index,density,diversity,score,label,is_seed\n");
  DecisionGraphData same = random_graph(5, 1);
  same.density.setConstant(2.0);
  same.diversity.setConstant(2.0);
  adaseg::write_decision_graph_svg(dir + "/same.svg", same);
  EXPECT_EQ(count(read_bytes(dir + "/same.svg"), "<circle"), 1u);
}
