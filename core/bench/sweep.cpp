// The measurement behind the defaults (run on demand by scripts/choose-defaults, never as a
// test): every reading of the paper's ambiguous steps times a grid of sigma, on the labelled
// maize plants and on synthetic primitives scenes (clean, 0.3% and 0.6% noise, two seeds).
// One CSV row per (cloud, reading, sigma): adjusted Rand index and segment count.
#include "adaseg/io/read_point_cloud.hpp"
#include "adaseg/metrics.hpp"
#include "adaseg/segment.hpp"
#include "adaseg/synthetic.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace adaseg;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: adaseg_sweep DATA_DIR [PRIMITIVE_POINTS]\n");
    return 2;
  }
  const std::string data = argv[1];
  const std::size_t primitive_points = argc > 2 ? std::stoul(argv[2]) : 30000;
  std::vector<std::pair<std::string, LabelledPoints>> clouds;
  std::vector<std::string> plants;
  for (const auto& entry : std::filesystem::directory_iterator(data + "/maize"))
    if (entry.path().extension() == ".ply") plants.push_back(entry.path().string());
  std::sort(plants.begin(), plants.end());
  for (const std::string& path : plants) {
    const PointCloud cloud = read_point_cloud(path);
    const PointProperty* label = cloud.find_property("label");
    if (!label) throw InputError(path + ": no 'label' property");
    clouds.push_back({"plant:" + std::filesystem::path(path).stem().string(),
                      {cloud.positions, std::vector<int>(label->values.begin(), label->values.end())}});
  }
  for (int seed : {1, 2})
    for (double noise : {0.0, 0.003, 0.006}) {
      char name[64];
      std::snprintf(name, sizeof name, "primitives:seed%d_noise%.3f", seed, noise);
      clouds.push_back({name, primitives_scene(primitive_points, noise, static_cast<std::uint64_t>(seed))});
    }

  const std::vector<double> sigmas = {0.001, 0.002, 0.003, 0.005, 0.0075, 0.01, 0.015, 0.02,
                                      0.03,  0.05,  0.075, 0.1,   0.15,   0.2,  0.3,   0.4};
  const std::vector<double> factors = {0.5, 1.0, 2.0, 4.0};  // automatic sigma
  std::printf("cloud,normals,relocation,gain,connectivity,reference,min_segment,sigma,ari,segments\n");
  for (const auto& [name, truth] : clouds) {
    for (int normals = 0; normals < 3; ++normals)
      for (int relocation = 0; relocation < 2; ++relocation)
        for (int gain = 0; gain < 2; ++gain)
          for (int connectivity = 0; connectivity < 2; ++connectivity) {
            if (relocation && normals) continue;  // relocation brings its own normals (Eq. 9)
            Params p;
            p.normal_method = normals ? NormalMethod::Robust : NormalMethod::Pca;
            p.robust_normals.reweighting = normals == 2 ? Reweighting::Stationary : Reweighting::Welsch;
            p.relocation = relocation ? NoiseRelocation::On : NoiseRelocation::Off;
            p.curvature_gain = gain ? CurvatureGain::Printed : CurvatureGain::One;
            p.connectivity = connectivity ? ConnectivityRule::Own : ConnectivityRule::Mutual;
            const Analysis analysis = analyse(truth.points, p);
            for (int reference = 0; reference < 2; ++reference)
              for (double min_segment : {1.0, 2.0, 3.0, 4.0}) {
                p.normal_reference = reference ? NormalReference::SegmentSeed : NormalReference::CurrentSeed;
                p.min_segment_neighbourhoods = min_segment;
                auto run = [&](const std::string& sigma_name) {
                  const Result r = grow(analysis, p);
                  std::printf("%s,%s,%s,%s,%s,%s,%.0f,%s,%.5f,%zu\n", name.c_str(),
                              normals == 0 ? "pca" : normals == 1 ? "welsch" : "stationary",
                              relocation ? "on" : "off", gain ? "printed" : "one",
                              connectivity ? "own" : "mutual", reference ? "segment" : "current",
                              min_segment, sigma_name.c_str(), adjusted_rand_index(truth.labels, r.labels),
                              r.segment_count);
                };
                for (double s : sigmas) {
                  p.sigma = s;
                  run(std::to_string(s));
                }
                for (double f : factors) {
                  p.sigma.reset();
                  p.sigma_factor = f;
                  run("auto" + std::to_string(f));
                }
              }
          }
    std::fflush(stdout);
  }
  return 0;
}
