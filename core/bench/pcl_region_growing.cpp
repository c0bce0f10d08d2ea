// PCL's NormalEstimationOMP + RegionGrowing with its tutorial settings, timed on the same
// cloud as adaseg (benchmark only; built when PCL is installed). Prints one line of
// key=value pairs like adaseg_benchmark: seconds, segments, unassigned points and, with a
// truth, the adjusted Rand index (PCL's unassigned points count as one part, as adaseg's -1).
#include "adaseg/io/read_point_cloud.hpp"
#include "adaseg/metrics.hpp"
#include "adaseg/synthetic.hpp"

#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: adaseg_pcl_benchmark POINTS | FILE [TRUTH_PROPERTY]\n");
    return 2;
  }
  adaseg::LabelledPoints cloud_in;
  const std::string what = argv[1];
  if (what.find_first_not_of("0123456789") == std::string::npos) {
    cloud_in = adaseg::primitives_scene(std::stoull(what), 0.001, 1);
  } else {
    const adaseg::PointCloud read = adaseg::read_point_cloud(what);
    cloud_in.points = read.positions;
    if (argc > 2) {
      const adaseg::PointProperty* truth = read.find_property(argv[2]);
      if (!truth) throw adaseg::InputError(what + ": no property " + argv[2]);
      cloud_in.labels.assign(truth->values.begin(), truth->values.end());
    }
  }
  const std::size_t n = static_cast<std::size_t>(cloud_in.points.rows());
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(n);
  for (std::size_t i = 0; i < n; ++i)
    (*cloud)[i] = pcl::PointXYZ(static_cast<float>(cloud_in.points(i, 0)), static_cast<float>(cloud_in.points(i, 1)),
                                static_cast<float>(cloud_in.points(i, 2)));

  const auto start = std::chrono::steady_clock::now();
  pcl::search::Search<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimator(omp_get_max_threads());
  estimator.setSearchMethod(tree);
  estimator.setInputCloud(cloud);
  estimator.setKSearch(50);
  estimator.compute(*normals);
  const double normal_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> growing;
  growing.setMinClusterSize(50);
  growing.setMaxClusterSize(1000000000);
  growing.setSearchMethod(tree);
  growing.setNumberOfNeighbours(30);
  growing.setInputCloud(cloud);
  growing.setInputNormals(normals);
  growing.setSmoothnessThreshold(static_cast<float>(3.0 / 180.0 * M_PI));
  growing.setCurvatureThreshold(1.0);
  std::vector<pcl::PointIndices> clusters;
  growing.extract(clusters);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<int> labels(n, -1);
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k].indices) labels[static_cast<std::size_t>(i)] = static_cast<int>(k);
  std::size_t unassigned = 0;
  for (int l : labels) unassigned += l < 0;
  std::printf("points=%zu threads=%d pcl_total=%.3f pcl_normals=%.3f pcl_segments=%zu pcl_unassigned=%.4f",
              n, omp_get_max_threads(), total, normal_seconds, clusters.size(),
              static_cast<double>(unassigned) / static_cast<double>(n));
  if (!cloud_in.labels.empty()) std::printf(" pcl_ari=%.4f", adaseg::adjusted_rand_index(cloud_in.labels, labels));
  std::printf("\n");
  return 0;
}
