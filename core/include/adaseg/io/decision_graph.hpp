// The decision graph of the paper's Figs. 3 and 6d: every point's representativeness rho
// (x axis) against its diversity delta (y axis), the seeds that started a segment marked in
// their segment's colour. Written as a picture (SVG) and as a table (CSV).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace adaseg {

struct DecisionGraphData {
  Eigen::VectorXd density;          // rho per point
  Eigen::VectorXd diversity;        // delta per point
  Eigen::VectorXd score;            // sp = log rho + log delta per point
  std::vector<int> labels;          // segment per point, -1 unassigned
  std::vector<int> segment_seeds;   // segment_seeds[k]: the point that started segment k
};

// An SVG scatter plot with axes, ticks and a title; seeds drawn larger, in segment_colour(k).
// Written atomically.
void write_decision_graph_svg(const std::string& path, const DecisionGraphData& graph,
                              const std::string& title = "Decision graph");

// One row per point: index,density,diversity,score,label,is_seed. Written atomically.
void write_decision_graph_csv(const std::string& path, const DecisionGraphData& graph);

}  // namespace adaseg
