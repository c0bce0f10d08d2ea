// The adaseg command line as a user runs it: outputs, refusals, exit codes, interruption.
#include "adaseg/io/read_point_cloud.hpp"
#include "adaseg/metrics.hpp"
#include "adaseg/segment.hpp"

#include "test_files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;
namespace fs = std::filesystem;
using namespace adaseg;
using testing::HasSubstr;

namespace {

struct CliRun {
  int exit_code;
  std::string err;
};

std::string dir() { return adaseg_test::fresh_test_dir("cli"); }

// Runs the command line with stderr (and stdout) captured in a file.
CliRun run(const std::vector<std::string>& args, const std::string& folder) {
  const std::string log = folder + "/stderr.txt";
  std::string command = "'" ADASEG_CLI "'";
  for (const auto& a : args) command += " '" + a + "'";
  command += " > '" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, adaseg_test::read_bytes(log)};
}

std::vector<std::string> files_in(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().filename() != "stderr.txt") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string make_scene(const std::string& folder, std::size_t points, const std::string& name = "scene.ply") {
  const std::string path = folder + "/" + name;
  const CliRun r = run({"synthetic", path, "--points", std::to_string(points), "--noise", "0.001", "--seed", "3", "-q"}, folder);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return path;
}

std::vector<int> labels_of(const std::string& path) {
  const PointCloud cloud = read_point_cloud(path);
  const PointProperty* label = cloud.find_property("label");
  EXPECT_NE(label, nullptr) << path;
  return label ? std::vector<int>(label->values.begin(), label->values.end()) : std::vector<int>{};
}

}  // namespace

TEST(Cli, SegmentWritesLabelsColoursStatsAndDecisionGraph) {
  const std::string d = dir();
  const std::string in = make_scene(d, 6000);
  const CliRun r = run({"segment", in, "-o", d + "/out.ply", "--stats", d + "/stats.json",
                     "--decision-graph", d + "/graph.svg", "--threads", "2"}, d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PointCloud out = read_point_cloud(d + "/out.ply");
  ASSERT_EQ(out.size(), 6000u);
  for (const char* name : {"label", "red", "green", "blue", "part"})
    EXPECT_NE(out.find_property(name), nullptr) << name;
  EXPECT_EQ(out.find_property("label")->type, ScalarType::Int32);
  // The same labels as the library on the same points (read back from the same file).
  const PointCloud input = read_point_cloud(in);
  const Result expected = segment(input.positions);
  EXPECT_EQ(labels_of(d + "/out.ply"), expected.labels);
  const std::string stats = adaseg_test::read_bytes(d + "/stats.json");
  EXPECT_THAT(stats, HasSubstr("\"segments\": " + std::to_string(expected.segment_count)));
  EXPECT_THAT(stats, HasSubstr("\"radius\""));
  EXPECT_THAT(adaseg_test::read_bytes(d + "/graph.svg"), HasSubstr("<svg"));
  std::ifstream csv(d + "/graph.csv");
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 6001u);
  // Progress went to stderr as plain stage lines (not a terminal).
  EXPECT_THAT(r.err, HasSubstr("adaseg: neighbours"));
}

TEST(Cli, InputLabelIsKeptRenamed) {
  const std::string d = dir();
  const std::string in = d + "/labelled.xyz";
  std::ofstream(in) << "x y z label\n" << [] {
    std::string rows;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j) rows += std::to_string(i * 0.01) + " " + std::to_string(j * 0.01) + " 0 7\n";
    return rows;
  }();
  const CliRun r = run({"segment", in, "-o", d + "/out.ply", "-q"}, d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PointCloud out = read_point_cloud(d + "/out.ply");
  ASSERT_NE(out.find_property("input_label"), nullptr);
  EXPECT_EQ(out.find_property("input_label")->values.front(), 7.0);
}

TEST(Cli, SameLabelsForOneAndTwoThreads) {
  const std::string d = dir();
  const std::string in = make_scene(d, 8000);
  ASSERT_EQ(run({"segment", in, "-o", d + "/one.ply", "--threads", "1", "-q"}, d).exit_code, 0);
  ASSERT_EQ(run({"segment", in, "-o", d + "/two.ply", "--threads", "2", "-q"}, d).exit_code, 0);
  EXPECT_EQ(labels_of(d + "/one.ply"), labels_of(d + "/two.ply"));
}

TEST(Cli, EvaluatePrintsTheAdjustedRandIndex) {
  const std::string d = dir();
  const std::string in = make_scene(d, 6000);
  const CliRun r = run({"evaluate", in, "--truth", "part"}, d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("adjusted Rand index 0."));
  const CliRun missing = run({"evaluate", in, "--truth", "nope"}, d);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("has no property 'nope'"));
}

TEST(Cli, NonFiniteRowsGetMinusOne) {
  const std::string d = dir();
  const std::string in = d + "/holes.xyz";
  {
    std::ofstream out(in);
    for (int i = 0; i < 30; ++i)
      for (int j = 0; j < 30; ++j) out << i * 0.01 << " " << j * 0.01 << " 0\n";
    out << "nan 0 0\n0 inf 0\n";
  }
  ASSERT_EQ(run({"segment", in, "-o", d + "/out.ply", "-q"}, d).exit_code, 0);
  const std::vector<int> labels = labels_of(d + "/out.ply");
  ASSERT_EQ(labels.size(), 902u);
  EXPECT_EQ(labels[900], -1);
  EXPECT_EQ(labels[901], -1);
  EXPECT_GE(*std::min_element(labels.begin(), labels.begin() + 900), 0);
}

TEST(Cli, RefusesBadInputNamingTheFileAndLeavesNoOutput) {
  const std::string d = dir();
  std::ofstream(d + "/garbage.ply") << "this is not a ply file\n";
  std::ofstream(d + "/ragged.xyz") << "0 0 0\n1 1\n";
  std::ofstream(d + "/few.xyz") << "0 0 0\n1 0 0\n0 1 0\n";
  std::ofstream(d + "/line.xyz") << [] {
    std::string rows;
    for (int i = 0; i < 50; ++i) rows += std::to_string(i) + " " + std::to_string(2 * i) + " 0\n";
    return rows;
  }();
  std::ofstream(d + "/same.xyz") << [] {
    std::string rows;
    for (int i = 0; i < 50; ++i) rows += "1 2 3\n";
    return rows;
  }();
  std::ofstream(d + "/cloud.unknown") << "0 0 0\n";
  const std::vector<std::string> before = files_in(d);
  struct Case {
    std::string file, message;
  };
  for (const Case& c : std::vector<Case>{{"missing.ply", "missing.ply"},
                                         {"garbage.ply", "garbage.ply"},
                                         {"ragged.xyz", "line 2"},
                                         {"few.xyz", "need at least"},
                                         {"line.xyz", "one line"},
                                         {"same.xyz", "identical"},
                                         {"cloud.unknown", "cloud.unknown"}}) {
    const CliRun r = run({"segment", d + "/" + c.file, "-o", d + "/out.ply"}, d);
    EXPECT_EQ(r.exit_code, 1) << c.file << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.file;
    EXPECT_THAT(r.err, HasSubstr(c.file)) << c.file;
  }
  EXPECT_EQ(files_in(d), before) << "an output or temporary file was left behind";
}

TEST(Cli, UsageErrorsExitWithTwo) {
  const std::string d = dir();
  const std::string in = make_scene(d, 2000);
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"segment", in, "-o", d + "/o.ply", "--sigma", "0"},
                                             {"segment", in, "-o", d + "/o.ply", "--sigma", "1.5"},
                                             {"segment", in, "-o", d + "/o.ply", "--sigma", "abc"},
                                             {"segment", in, "-o", d + "/o.ply", "--threads", "0"},
                                             {"segment", in, "-o", d + "/o.ply", "--bogus"},
                                             {"segment", in},
                                             {"frobnicate"},
                                             {}}) {
    const CliRun r = run(args, d);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("usage:"));
  }
  EXPECT_FALSE(fs::exists(d + "/o.ply"));
}

TEST(Cli, NeverOverwritesWithoutForceNorTheInput) {
  const std::string d = dir();
  const std::string in = make_scene(d, 2000);
  const std::string before = adaseg_test::read_bytes(in);
  std::ofstream(d + "/existing.ply") << "keep me";
  CliRun r = run({"segment", in, "-o", d + "/existing.ply"}, d);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("--force"));
  EXPECT_EQ(adaseg_test::read_bytes(d + "/existing.ply"), "keep me");
  r = run({"segment", in, "-o", in, "--force"}, d);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("is the input file"));
  EXPECT_EQ(adaseg_test::read_bytes(in), before);
  r = run({"segment", in, "-o", d + "/existing.ply", "--force", "-q"}, d);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(adaseg_test::read_bytes(d + "/existing.ply"), "keep me");
  r = run({"segment", in, "-o", d + "/no/such/folder/out.ply"}, d);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("does not exist"));
}

TEST(Cli, InterruptStopsPromptlyAndWritesNothing) {
  const std::string d = dir();
  const std::string in = make_scene(d, 400000, "big.ply");
  const std::vector<std::string> before = files_in(d);
  std::vector<std::string> args = {ADASEG_CLI, "segment", in, "-o", d + "/out.ply", "--stats", d + "/s.json"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, (d + "/stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, ADASEG_CLI, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const auto sent = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << adaseg_test::read_bytes(d + "/stderr.txt");
  EXPECT_LT(seconds, 5.0) << "did not stop promptly";
  EXPECT_THAT(adaseg_test::read_bytes(d + "/stderr.txt"), HasSubstr("interrupted"));
  EXPECT_EQ(files_in(d), before);
}
