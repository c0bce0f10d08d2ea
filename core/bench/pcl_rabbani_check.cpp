// Benchmark-only check (built with ADASEG_BUILD_PCL_BENCHMARK=ON): our Rabbani region growing
// against pcl::RegionGrowing on the same cloud and the same normals and curvature (ours, from
// the K nearest points), with the same settings. Prints the segment counts and the adjusted
// Rand index between the two labellings, per file and setting. The two differ only where ties
// are broken differently (equal curvatures in the seed order, equal distances in the kNN).
//
//   adaseg_pcl_rabbani_check FILE... (PLY, PCD, XYZ, meshes; default: a synthetic scene)
#include "adaseg/baselines/region_growing_rabbani.hpp"
#include "adaseg/io/read_point_cloud.hpp"
#include "adaseg/metrics.hpp"
#include "adaseg/synthetic.hpp"

#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

std::vector<int> pcl_labels(const adaseg::Points& points, const adaseg::Normals& normals,
                            const Eigen::VectorXd& curvature, const adaseg::RabbaniParams& params) {
  const std::size_t n = static_cast<std::size_t>(points.rows());
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr pcl_normals(new pcl::PointCloud<pcl::Normal>);
  cloud->resize(n);
  pcl_normals->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    (*cloud)[i] = pcl::PointXYZ(static_cast<float>(points(r, 0)), static_cast<float>(points(r, 1)),
                                static_cast<float>(points(r, 2)));
    (*pcl_normals)[i] = pcl::Normal(static_cast<float>(normals(r, 0)), static_cast<float>(normals(r, 1)),
                                    static_cast<float>(normals(r, 2)));
    (*pcl_normals)[i].curvature = static_cast<float>(curvature[r]);
  }
  pcl::search::Search<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> growing;
  growing.setMinClusterSize(static_cast<int>(params.min_cluster_size));
  growing.setMaxClusterSize(1000000000);
  growing.setSearchMethod(tree);
  growing.setNumberOfNeighbours(static_cast<unsigned int>(params.growing_neighbours));
  growing.setInputCloud(cloud);
  growing.setInputNormals(pcl_normals);
  growing.setSmoothnessThreshold(static_cast<float>(params.angle_degrees / 180.0 * M_PI));
  growing.setCurvatureThreshold(static_cast<float>(params.curvature_threshold));
  std::vector<pcl::PointIndices> clusters;
  growing.extract(clusters);
  std::vector<int> labels(n, -1);
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (const auto i : clusters[c].indices) labels[static_cast<std::size_t>(i)] = static_cast<int>(c);
  return labels;
}

void check(const std::string& name, const adaseg::Points& points) {
  adaseg::Execution execution;
  adaseg::Normals normals;
  Eigen::VectorXd curvature;
  adaseg::knn_normals(points, 50, normals, curvature, execution);
  for (double angle : {3.0, 8.0, 12.0}) {
    adaseg::RabbaniParams params;
    params.angle_degrees = angle;
    const std::vector<int> ours = adaseg::grow_rabbani(points, normals, curvature, params);
    const std::vector<int> theirs = pcl_labels(points, normals, curvature, params);
    std::printf("%s: %zu points, %g deg: ours %zu segments, PCL %zu segments, ARI %.4f\n",
                name.c_str(), static_cast<std::size_t>(points.rows()), angle,
                adaseg::segment_count(ours), adaseg::segment_count(theirs),
                adaseg::adjusted_rand_index(ours, theirs));
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) {
      check("primitives_scene(20000, 0.002)", adaseg::primitives_scene(20000, 0.002, 1).points);
      return 0;
    }
    for (int a = 1; a < argc; ++a) check(argv[a], adaseg::read_point_cloud(argv[a]).positions);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adaseg_pcl_rabbani_check: %s\n", e.what());
    return 1;
  }
  return 0;
}
