// Runs the facexfer binary as a user would: exit codes, messages, nothing written on failure.
#include "core/io/mesh_io.h"
#include "core/mesh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace fx {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int code;
  std::string out;  // stdout and stderr
};

// Every run shares one template-landmark cache inside the build tree (not the user's ~/.cache)
// and finds the default template in the data folder CMake was given, wherever the build is.
void set_test_environment() {
  ::setenv("FACEXFER_CACHE", FACEXFER_TEST_CACHE, 1);
  ::setenv("FACEXFER_DATA", FACEXFER_TEST_DATA, 1);
}

CommandResult run(const std::string& args) {
  set_test_environment();
  const std::string cmd = std::string(FACEXFER_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

int file_count(const fs::path& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(Cli, HelpAndUsage) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("info --help").code, 0);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("clean only-one-arg.obj").code, 2);  // no -o
  EXPECT_EQ(run("info a.obj b.obj").code, 2);
  const CommandResult format = run("fit --target t.obj --out o --outputs obj,fbx");  // not a format we write
  EXPECT_EQ(format.code, 2);
  EXPECT_NE(format.out.find("fbx"), std::string::npos) << format.out;
}

// main restarts itself once with glibc's huge-page tunable added to what the user set, and
// leaves it alone when the user chose (hugetlb=0: e.g. under valgrind); --version reports it.
TEST(Cli, RestartsWithHugePagesUnlessTheUserChose) {
  ::unsetenv("GLIBC_TUNABLES");
  const CommandResult plain = run("--version");
  ASSERT_EQ(plain.code, 0) << plain.out;
  EXPECT_NE(plain.out.find("facexfer "), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("huge pages advised"), std::string::npos) << plain.out;
  ::setenv("GLIBC_TUNABLES", "glibc.malloc.check=0", 1);  // the user's own tunables stay
  const CommandResult kept = run("--version");
  EXPECT_NE(kept.out.find("huge pages advised"), std::string::npos) << kept.out;
  ::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=0", 1);
  const CommandResult off = run("--version");
  EXPECT_EQ(off.code, 0);
  EXPECT_NE(off.out.find("4 KiB pages"), std::string::npos) << off.out;
  ::unsetenv("GLIBC_TUNABLES");
  // Not for a batch of several jobs (their huge-page faults contend).
  for (const char* jobs : {"-j 2", "-j2", "--jobs 2", "--jobs=2"}) {
    const CommandResult batch = run(std::string("--version batch ") + jobs);
    EXPECT_NE(batch.out.find("4 KiB pages"), std::string::npos) << jobs << ": " << batch.out;
  }
  EXPECT_NE(run("--version batch -j 1").out.find("huge pages advised"), std::string::npos);
  // Exit codes and arguments pass through the restart.
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, InfoAndCleanOnAGoodMesh) {
  test::TempDir dir;
  test::write_text(dir.file("soup.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 4 5 6\n");
  const CommandResult info = run("info --json " + dir.file("soup.obj"));
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("\"welded_vertices\": 2"), std::string::npos) << info.out;
  const CommandResult clean =
      run("clean " + dir.file("soup.obj") + " -o " + dir.file("clean.ply") + " --report " + dir.file("report.json"));
  ASSERT_EQ(clean.code, 0) << clean.out;
  EXPECT_TRUE(fs::exists(dir.file("clean.ply")));
  EXPECT_TRUE(fs::exists(dir.file("report.json")));
  EXPECT_NE(clean.out.find("kept: 4 vertices, 2 triangles"), std::string::npos) << clean.out;
}

struct BadInput {
  const char* name;
  std::string content;
  const char* message;
};

TEST(Cli, BadInputsFailCleanlyAndWriteNothing) {
  const std::vector<BadInput> cases = {
      {"empty.obj", "", "empty file"},
      {"garbage.obj",
       std::string("\x7f"
                   "ELF\x02\x01\x01\0\0\0",
                   10),
       "binary"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "out of range"},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "index 0"},
      {"short.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "at least 3"},
      {"latin1.obj", "v 0 0 0\ng t\xeate\n", "UTF-8"},
      {"huge.ply",
       std::string("ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
                   "property float x\nproperty float y\nproperty float z\nend_header\n"),
       "claims"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format"},
      {"trunc.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "end_header\n0 0 0\n1 0",
       "truncated"},
      {"flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "no usable triangles"},
  };
  for (const auto& c : cases) {
    test::TempDir dir;
    test::write_text(dir.file(c.name), c.content);
    const CommandResult r = run("clean " + dir.file(c.name) + " -o " + dir.file("out.obj"));
    EXPECT_EQ(r.code, 3) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(dir.file(c.name)), std::string::npos) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.name << ": " << r.out;
    EXPECT_EQ(file_count(dir.path()), 1) << c.name << ": something was written";
  }
}

TEST(Cli, MissingFileIsIoError) {
  const CommandResult r = run("info /nonexistent/head.obj");
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.out.find("/nonexistent/head.obj"), std::string::npos);
}

TEST(Cli, LandmarksOnAFacelessMeshSayNoFaceAndWriteNothing) {
  test::TempDir dir;
  const Mesh sphere = test::sphere_mesh(3.0, 3);
  std::string obj;
  for (int v = 0; v < sphere.vertex_count(); ++v)
    obj += "v " + std::to_string(sphere.V(v, 0)) + " " + std::to_string(sphere.V(v, 1)) + " " +
           std::to_string(sphere.V(v, 2)) + "\n";
  for (int t = 0; t < sphere.triangle_count(); ++t)
    obj += "f " + std::to_string(sphere.F(t, 0) + 1) + " " + std::to_string(sphere.F(t, 1) + 1) + " " +
           std::to_string(sphere.F(t, 2) + 1) + "\n";
  test::write_text(dir.file("ball.obj"), obj);
  const CommandResult r =
      run("landmarks " + dir.file("ball.obj") + " -o " + dir.file("l.json") + " --overlay " + dir.file("o.png"));
  EXPECT_EQ(r.code, 5) << r.out;
  EXPECT_NE(r.out.find("no face found in " + dir.file("ball.obj") + " after"), std::string::npos) << r.out;
  EXPECT_EQ(file_count(dir.path()), 1);
}

TEST(Cli, FitRejectsABrokenTargetAndWritesNothing) {
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  test::write_text(dir.file("broken.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n");
  const CommandResult r =
      run("fit --target " + dir.file("broken.ply") + " --out " + dir.file("out") + " --target-landmarks " +
          (shared / "bench/ict-dev/ict-01-scan-cm/manual_landmarks.pp").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("broken.ply"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir.file("out")));
}

// A CSV of `count` copies of the coarse ict-dev case (its manual landmarks), plus extra rows.
std::string coarse_list(const fs::path& shared, const test::TempDir& dir, int count, const std::string& extra = "") {
  const fs::path c = shared / "bench/ict-dev/ict-04-coarse-zup";
  std::string csv = "mesh,landmarks,name\n";
  for (int i = 0; i < count; ++i)
    csv += (c / "target.obj").string() + "," + (c / "manual_landmarks.pp").string() + ",head" + std::to_string(i) + "\n";
  test::write_text(dir.file("list.csv"), csv + extra);
  return dir.file("list.csv");
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Cli, BatchKilledMidwayResumesAndLeavesNoHalfWrittenOutput) {
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  const std::string list = coarse_list(shared, dir, 4);
  const fs::path out = dir.path() / "out";
  set_test_environment();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl(FACEXFER_BINARY, FACEXFER_BINARY, "batch", "--targets", list.c_str(), "--out", out.c_str(), "-q",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Kill -9 as soon as the first target is complete (the second is then being written). A child
  // that ends by itself first (an error, or a machine fast enough to finish) ends the wait.
  int status = 0;
  bool exited = false;
  while (!fs::exists(out / "head0" / "report.json"))
    if (::waitpid(child, &status, WNOHANG) == child) {
      exited = true;
      break;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  if (!exited) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
  }
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch ended by itself before it could be killed (exit "
                                   << (WIFEXITED(status) ? WEXITSTATUS(status) : -1) << ")";
  for (const std::string& e : entries(out))
    if (e[0] != '.') {
      EXPECT_TRUE(fs::exists(out / e / "report.json")) << e << " is visible but incomplete";
    }

  const CommandResult again = run("batch --targets " + list + " --out " + out.string());
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(entries(out), (std::vector<std::string>{"head0", "head1", "head2", "head3", "report.html", "summary.csv",
                                                    "summary.json", "three", "viewer.html"}));
  for (int i = 0; i < 4; ++i) {
    const fs::path t = out / ("head" + std::to_string(i));
    EXPECT_TRUE(fs::exists(t / "report.json"));
    EXPECT_TRUE(fs::exists(t / ("head" + std::to_string(i) + ".glb")));
    EXPECT_EQ(entries(t / "expressions").size(), 53u);
  }
  EXPECT_NE(again.out.find("skipped (complete)"), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find(" 0 skipped"), std::string::npos) << again.out;  // head0 at least was kept
}

TEST(Cli, BatchShardsSplitTheListAndBrokenTargetsGiveExitCode6) {
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  test::write_text(dir.file("broken.obj"), "v 1 2\n");
  const std::string list = coarse_list(shared, dir, 3, "broken.obj,,broken\n");
  std::vector<std::string> seen;
  int broken_code = -1;
  for (const char* shard : {"1/2", "2/2"}) {
    const fs::path out = dir.path() / (std::string("out") + shard[0]);
    const CommandResult r =
        run("batch --targets " + list + " --out " + out.string() + " --no-expressions --no-glb -j 2 --shard " + shard);
    for (const std::string& e : entries(out))
      if (e.rfind("head", 0) == 0) seen.push_back(e);
    EXPECT_TRUE(fs::exists(out / ("summary-shard-" + std::string(1, shard[0]) + "-of-2.json"))) << r.out;
    if (r.out.find("failed broken") != std::string::npos) {
      broken_code = r.code;
      EXPECT_NE(r.out.find("broken.obj"), std::string::npos) << r.out;
    } else {
      EXPECT_EQ(r.code, 0) << r.out;
    }
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<std::string>{"head0", "head1", "head2"}));
  EXPECT_EQ(broken_code, 6);
  EXPECT_EQ(run("batch --targets " + list + " --out " + dir.file("x") + " --shard 3/2").code, 2);  // a bad command line
  EXPECT_FALSE(fs::exists(dir.file("x")));
}

TEST(Cli, FitRefusesToReplaceAFolderThatIsNotItsOutput) {
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  fs::create_directories(dir.path() / "photos");
  test::write_text(dir.file("photos/cat.jpg"), "meow");
  const fs::path c = shared / "bench/ict-dev/ict-04-coarse-zup";
  const CommandResult r = run("fit --target " + (c / "target.obj").string() + " --target-landmarks " +
                              (c / "manual_landmarks.pp").string() + " --out " + dir.file("photos"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("not an earlier output"), std::string::npos) << r.out;
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"photos"});
  EXPECT_EQ(entries(dir.path() / "photos"), std::vector<std::string>{"cat.jpg"});
}

// A researcher's LJSON file (menpo's layout, the case's 68 true points) as `compare --manual`:
// read as the iBUG 68, the automatic and manual fits compared on them.
TEST(Cli, CompareReadsAManualLjsonFile) {
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  const fs::path c = shared / "bench/ict-dev/ict-04-coarse-zup";
  std::ifstream case_file(c / "case.json");
  const auto ids = nlohmann::json::parse(case_file).at("landmarks68_template_vertices");
  const Mesh truth = read_mesh((c / "gt_neutral.obj").string());
  nlohmann::json points = nlohmann::json::array();
  for (int k = 0; k < 68; ++k) {
    const int v = ids[static_cast<std::size_t>(k)].get<int>();
    points.push_back({truth.V(v, 0), truth.V(v, 1), truth.V(v, 2)});
  }
  const nlohmann::json ljson = {{"groups",
                                 {{"face_ibug_68",
                                   {{"landmarks", {{"connectivity", nlohmann::json::array()}, {"points", points}}},
                                    {"labels", {{{"label", "jaw"}, {"mask", {0, 1, 2}}}}}}}}},
                                {"version", 3}};
  test::write_text(dir.file("scan.ljson"), ljson.dump(4));
  const CommandResult r = run("compare --target " + (c / "target.obj").string() + " --manual " + dir.file("scan.ljson") +
                              " --out " + dir.file("out") + " -q --no-expressions --no-glb --no-previews");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream compare(dir.file("out/compare.json"));
  const auto j = nlohmann::json::parse(compare);
  ASSERT_TRUE(j.contains("landmarks")) << j.dump();
  EXPECT_GE(j["landmarks"].size(), 40u);  // the points both sides have (the detector leaves some out)
  EXPECT_TRUE(j["landmarks"].contains("right_eye_outer"));
  // The manual fit used all 68, in iBUG order: the template's refined points land near them.
  std::ifstream used(dir.file("out/manual/target_landmarks.json"));
  EXPECT_EQ(nlohmann::json::parse(used).at("landmarks").size(), 68u);
  EXPECT_LT(j["fitted_landmark_mean"].get<double>(), 0.1 * j["interocular"].get<double>()) << j.dump();
}

TEST(Cli, InfoOnDefaultTemplate) {
  FX_REQUIRE_SHARED(shared);
  const CommandResult r = run("info");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("vertices 26719"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kept: 14062 vertices"), std::string::npos) << r.out;
}

TEST(Cli, FitWithDetectedLandmarksLandsNearTheGroundTruth) {
  // The whole unattended path on a real case: landmarks detected on target and template, the
  // similarity refined by ICP to convergence, the slide towards the similarity-placed template.
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  const fs::path c = shared / "bench/ict-dev/ict-01-scan-cm";
  const CommandResult r = run("fit --target " + (c / "target.obj").string() + " --out " + dir.file("out") +
                              " -q --no-expressions --no-glb --no-previews");
  ASSERT_EQ(r.code, 0) << r.out;
  const Mesh fitted = read_mesh(dir.file("out/neutral.obj"));
  const Mesh truth = read_mesh((c / "gt_neutral.obj").string());
  ASSERT_EQ(fitted.vertex_count(), truth.vertex_count());
  // ICT's narrow face (vertices 0-6705, as score.py); the case is in cm at scale 1: ×10 is mm.
  double sum = 0;
  for (int v = 0; v < 6706; ++v) sum += (fitted.V.row(v) - truth.V.row(v)).norm() * 10;
  EXPECT_LT(sum / 6706, 1.5);  // measured 1.13 mm (1.68 with 3 ICP rounds and the dense warp as the slide's rest)
}

TEST(Cli, LandmarksRefinedByTheFitLieNearTheGroundTruth) {
  // By default `landmarks` fits the template with the detected points and writes the template's
  // own 68 landmarks where the fit put them; --refine none writes the detector's points.
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  const fs::path c = shared / "bench/ict-dev/ict-01-scan-cm";
  const CommandResult fitted = run("landmarks " + (c / "target.obj").string() + " -o " + dir.file("fit.json") + " -q");
  ASSERT_EQ(fitted.code, 0) << fitted.out;
  const CommandResult detected =
      run("landmarks " + (c / "target.obj").string() + " -o " + dir.file("det.json") + " -q --refine none");
  ASSERT_EQ(detected.code, 0) << detected.out;
  EXPECT_EQ(run("landmarks " + (c / "target.obj").string() + " -o " + dir.file("x.json") + " --refine maybe").code, 2);
  EXPECT_FALSE(fs::exists(dir.file("x.json")));
  std::ifstream cj((c / "case.json").string());
  const auto ids = nlohmann::json::parse(cj)["landmarks68_template_vertices"];
  const Mesh truth = read_mesh((c / "gt_neutral.obj").string());
  // Error of the 9 named points in mm (the case is in cm at scale 1).
  auto error9 = [&](const std::string& file, double& worst) {
    std::ifstream f(file);
    const auto pts = nlohmann::json::parse(f)["landmarks"];
    const std::pair<const char*, int> named[] = {
        {"right_eye_outer", 36},    {"right_eye_inner", 39},   {"left_eye_inner", 42},
        {"left_eye_outer", 45},     {"nose_tip", 30},          {"subnasale", 33},
        {"right_mouth_corner", 48}, {"left_mouth_corner", 54}, {"chin", 8}};
    double sum = 0;
    int n = 0;
    worst = 0;
    for (const auto& [name, k] : named) {
      if (!pts.contains(name)) continue;
      const auto& xyz = pts[name]["xyz"];
      const Eigen::Vector3d p(xyz[0].get<double>(), xyz[1].get<double>(), xyz[2].get<double>());
      const double e = (p - truth.V.row(ids[k].get<int>()).transpose()).norm() * 10;
      sum += e, ++n, worst = std::max(worst, e);
    }
    EXPECT_EQ(n, 9) << file;
    return sum / std::max(n, 1);
  };
  double worst_fit = 0, worst_detected = 0;
  const double fit_mean = error9(dir.file("fit.json"), worst_fit);
  const double detected_mean = error9(dir.file("det.json"), worst_detected);
  EXPECT_LT(fit_mean, 1.8);            // measured 1.27 mm
  EXPECT_LT(worst_fit, 3.5);           // measured 2.54 mm
  EXPECT_GT(detected_mean, fit_mean);  // measured 2.80 mm: the refinement is what makes the difference
}

}  // namespace
}  // namespace fx
