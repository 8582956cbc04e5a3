// The orthocast command line: bad input gets one clear line on stderr, a non-zero exit code and no
// output files; good input writes cast.stl and design.json.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "geometry/mesh_io.hpp"
#include "optimize/pipeline/subprocess.hpp"
#include "shared_data.hpp"
#include "test_meshes.hpp"

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code;
  std::string err;
};

// Each test gets its own folder: ctest runs the tests of this file in parallel processes.
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return fs::path(::testing::TempDir()) / (std::string("cli_") + info->name());
}

// `orthocast args` (the arguments split at spaces: the tests' paths have none), no shell; its exit code (-1
// when it did not run to its end) and its stderr.
CliRun run(const std::string& args) {
  const fs::path err = test_dir() / "stderr.txt";
  std::vector<std::string> argv = {ORTHOCAST_CLI};
  std::istringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  const int exit_code = orthocast::optimize::run_program(argv, {"", err});
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  return {exit_code, s.str()};
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_dir();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    config_ = write("config.json",
                    R"({"clip": [{"point": [327.10, 336.81, 32.70], "normal": [0.5226, -0.4599, 0.7179]},
      {"point": [425.28, 250.41, 167.57], "normal": [-0.5226, 0.4599, -0.7179]}], "remesh": {"target_edge_mm": 2.5}})");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // Runs a design expected to fail: exit code 2, a one-line error naming `fragment`, no output folder.
  void expect_bad_input(const std::string& scan, const fs::path& config, const std::string& fragment) {
    const fs::path out = dir_ / "out";
    const CliRun r =
        run("design " + scan + " --config " + config.string() + " -o " + out.string() + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    std::string line = r.err;
    while (!line.empty() && (line.front() == '\n')) line.erase(line.begin());
    EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << "one line expected: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "no output may be written on bad input";
    fs::remove(dir_ / "stderr.txt");
  }
  fs::path dir_, config_;
};

const std::string kCoarse = std::string(ORTHOCAST_SHARED_DATA) + "/forearm_hand_coarse.stl";

TEST_F(Cli, MissingScan) { expect_bad_input((dir_ / "none.stl").string(), config_, "does not exist"); }

TEST_F(Cli, EmptyAndTruncatedScan) {
  expect_bad_input(write("empty.stl", "").string(), config_, "empty");
  expect_bad_input(write("trunc.stl", std::string(84, '\x01')).string(), config_, "truncated");
}

TEST_F(Cli, UnknownFormat) {
  expect_bad_input(write("scan.3mf", "x").string(), config_, "unknown mesh format");
}

TEST_F(Cli, BadConfig) {
  ORTHOCAST_REQUIRE_SHARED_DATA(kCoarse);
  expect_bad_input(kCoarse, write("bad.json", R"({"clip": [], "flare": {}})"), "exactly two planes");
  expect_bad_input(kCoarse, write("typo.json", R"({"clip": [{"point": [0,0,0], "normal": [0,0,1]},
    {"point": [0,0,9], "normal": [0,0,-1]}], "solid": {"thicknes_mm": 2}})"),
                   "unknown key 'solid.thicknes_mm'");
  expect_bad_input(kCoarse, dir_ / "no-config.json", "cannot be read");
}

TEST_F(Cli, ScanInMetresWhenUnitsSayMm) {
  // A 0.3 m limb written in metres.
  std::ostringstream s;
  s << "solid m\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.3 0 0\nvertex 0 0.1 "
       "0\nendloop\nendfacet\nendsolid m\n";
  expect_bad_input(write("metres.stl", s.str()).string(), config_, "not in mm");
}

TEST_F(Cli, ClipPlaneMissingTheScan) {
  ORTHOCAST_REQUIRE_SHARED_DATA(kCoarse);
  expect_bad_input(kCoarse, write("miss.json", R"({"clip": [{"point": [3000, 0, 0], "normal": [1, 0, 0]},
    {"point": [4000, 0, 0], "normal": [-1, 0, 0]}]})"),
                   "misses the scan");
}

TEST_F(Cli, DesignsTheCoarseForearm) {
  ORTHOCAST_REQUIRE_SHARED_DATA(kCoarse);
  const fs::path out = dir_ / "cast";
  const CliRun r = run("design " + kCoarse + " --config " + config_.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "cast.stl"));
  EXPECT_TRUE(fs::exists(out / "design.json"));
  EXPECT_NE(r.err.find("[7/7] solid"), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temp file left";
}

// What a folder holds, per file: the bytes, or for JSON the content without the run's own timings and header
// (which differ between two runs of the same design).
std::map<std::string, std::string> folder_content(const fs::path& dir) {
  std::map<std::string, std::string> content;
  if (!fs::exists(dir)) return content;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    std::string text = bytes.str();
    if (e.path().extension() == ".json") {
      nlohmann::json j = nlohmann::json::parse(text);
      j.erase("timings_s");
      j.erase("orthocast");
      text = j.dump();
    }
    content[fs::relative(e.path(), dir).string()] = text;
  }
  return content;
}

// Starts `orthocast args...` (no shell) and returns its pid.
pid_t spawn_cli(const std::vector<std::string>& args) {
  std::vector<std::string> all = {ORTHOCAST_CLI};
  all.insert(all.end(), args.begin(), args.end());
  const pid_t pid = orthocast::optimize::start_program(all);
  EXPECT_GT(pid, 0);
  return pid;
}

TEST_F(Cli, AKilledRunLeavesTheOldOutputsOrTheNewNeverAMix) {
  ORTHOCAST_REQUIRE_SHARED_DATA(kCoarse);
  // Run A (a 2 mm wall) and run B (3 mm) of the same scan: the same file names, different files.
  const fs::path thick = write(
      "thick.json", R"({"clip": [{"point": [327.10, 336.81, 32.70], "normal": [0.5226, -0.4599, 0.7179]},
      {"point": [425.28, 250.41, 167.57], "normal": [-0.5226, 0.4599, -0.7179]}], "remesh": {"target_edge_mm": 2.5},
      "solid": {"thickness_mm": 3}})");
  const fs::path a = dir_ / "a", b = dir_ / "b", out = dir_ / "out";
  ASSERT_EQ(run("design " + kCoarse + " -c " + config_.string() + " -o " + a.string() + " -q --keep-stages")
                .exit_code,
            0);
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run("design " + kCoarse + " -c " + thick.string() + " -o " + b.string() + " -q --keep-stages")
                .exit_code,
            0);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto old_content = folder_content(a), new_content = folder_content(b);
  ASSERT_NE(old_content, new_content);
  // Kill run B, writing over a copy of A: at moments over the last quarter of its run, and in its writes - as
  // soon as its first output file (cast.stl) exists, and as soon as its last one (design.json) does.
  const auto kill_when = [&](const std::function<bool(pid_t)>& now) {
    fs::remove_all(out);
    fs::copy(a, out, fs::copy_options::recursive);
    const pid_t pid =
        spawn_cli({"design", kCoarse, "-c", thick.string(), "-o", out.string(), "-q", "--keep-stages"});
    int status = 0;
    bool exited = false;
    while (!now(pid) && !(exited = waitpid(pid, &status, WNOHANG) == pid))
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    if (!exited) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
    }
    return folder_content(out);
  };
  const auto staged = [&](const char* file) {
    return [&, file](pid_t pid) {
      return fs::exists(fs::path(out.string() + ".orthocast-staging-" + std::to_string(pid)) / file);
    };
  };
  int saw_old = 0, saw_new = 0;
  std::vector<std::pair<std::string, std::function<bool(pid_t)>>> moments;
  for (int k = 0; k < 6; ++k) {
    const double at = run_s * (0.75 + 0.05 * k);
    moments.push_back({"at " + std::to_string(at) + " s",
                       [at, t0 = std::make_shared<std::chrono::steady_clock::time_point>()](pid_t) {
                         if (*t0 == std::chrono::steady_clock::time_point{})
                           *t0 = std::chrono::steady_clock::now();
                         return std::chrono::steady_clock::now() - *t0 > std::chrono::duration<double>(at);
                       }});
  }
  moments.push_back({"writing cast.stl", staged("cast.stl")});
  moments.push_back({"writing the stage meshes", staged("remeshed.stl")});
  moments.push_back({"writing design.json", staged("design.json")});
  for (const auto& [when, now] : moments) {
    const auto content = kill_when(now);
    EXPECT_TRUE(content == old_content || content == new_content)
        << "killed " << when << ": a mix of two runs";
    saw_old += content == old_content;
    saw_new += content == new_content;
  }
  RecordProperty("old_new", std::to_string(saw_old) + "/" + std::to_string(saw_new));
  // The next run clears the stagings the killed runs left.
  ASSERT_EQ(run("design " + kCoarse + " -c " + thick.string() + " -o " + out.string() + " -q").exit_code, 0);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find("orthocast-staging"), std::string::npos) << e.path();
}

TEST_F(Cli, TheTimeLimitStopsARunAndWritesNothing) {
  ORTHOCAST_REQUIRE_SHARED_DATA(kCoarse);
  const fs::path out = dir_ / "out";
  const auto start = std::chrono::steady_clock::now();
  const CliRun r =
      run("design " + kCoarse + " -c " + config_.string() + " -o " + out.string() + " -q --time-limit 0.3");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find("--time-limit of 0.3 s reached"), std::string::npos) << r.err;
  EXPECT_LT(s, 1.5);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find("orthocast-staging"), std::string::npos) << e.path();
}

// An analysis far too large for the direct solver (a 0.02 mm mesh of a block: ~10^9 dofs) is refused before any
// meshing, within seconds, with the estimate and the mesh size that would fit; nothing is written.
TEST_F(Cli, RefusesAnAnalysisTooLargeToSolveBeforeMeshing) {
  orthocast::geometry::write_stl(dir_ / "block.stl", orthocast::test::box(10, 4, 2));
  const fs::path loads = write("fine.json", R"({"fixed": [{"plane": {"point": [0, 0, 0], "normal": [1, 0, 0]}}],
      "pressure": [{"mpa": 1.0, "faces": {"plane": {"point": [10, 0, 0], "normal": [1, 0, 0]}}}],
      "mesh": {"max_edge_mm": 0.02, "surface": "refine"}})");
  const fs::path out = dir_ / "fea";
  const auto start = std::chrono::steady_clock::now();
  const CliRun r = run("analyze " + (dir_ / "block.stl").string() + " --loads " + loads.string() + " -o " +
                       out.string() + " --quiet");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the FE mesh would have about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("use mesh.max_edge_mm >= "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// The iterative solver through the command line, on one process and on two MPI ranks (rank 1 serves the
// solves): the same answer as the direct solver, and fea.json says which solver, how many ranks and iterations.
TEST_F(Cli, AnalyzesWithTheIterativeSolverOnOneAndOnTwoMpiRanks) {
#ifndef ORTHOCAST_MPIEXEC
  GTEST_SKIP() << "built without PETSc";
#else
  orthocast::geometry::write_stl(dir_ / "block.stl", orthocast::test::box(10, 4, 2));
  const std::string body = R"("fixed": [{"plane": {"point": [0, 0, 0], "normal": [1, 0, 0]}}],
      "pressure": [{"mpa": 1.0, "faces": {"plane": {"point": [10, 0, 0], "normal": [1, 0, 0]}}}],
      "mesh": {"max_edge_mm": 1}, "stress": {"hot_spot_check": false})";
  const fs::path direct = write("direct.json", "{" + body + R"(, "solver": "direct"})");
  const fs::path iterative = write("iterative.json", "{" + body + R"(, "solver": "iterative"})");
  const std::string solid = (dir_ / "block.stl").string();
  ASSERT_EQ(run("analyze " + solid + " --loads " + direct.string() + " -o " + (dir_ / "d").string()).exit_code, 0);
  CliRun r = run("analyze " + solid + " --loads " + iterative.string() + " -o " + (dir_ / "i1").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> mpirun = {"env",
                                           "OMPI_ALLOW_RUN_AS_ROOT=1",
                                           "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
                                           ORTHOCAST_MPIEXEC,
                                           "-n",
                                           "2",
                                           "--oversubscribe",
                                           ORTHOCAST_CLI,
                                           "analyze",
                                           solid,
                                           "--loads",
                                           iterative.string(),
                                           "-o",
                                           (dir_ / "i2").string()};
  ASSERT_EQ(orthocast::optimize::run_program(mpirun, {"", dir_ / "mpi_err.txt"}), 0);
  const auto results = [&](const char* out) {
    return nlohmann::json::parse(std::ifstream(dir_ / out / "fea.json"))["results"];
  };
  const nlohmann::json d = results("d"), i1 = results("i1"), i2 = results("i2");
  EXPECT_EQ(d["solver"], "CHOLMOD supernodal LLT");
  EXPECT_EQ(i1["solver_ranks"], 1);
  EXPECT_EQ(i2["solver_ranks"], 2);
  for (const nlohmann::json* i : {&i1, &i2}) {
    EXPECT_NE((*i)["solver"].get<std::string>().find("PETSc CG"), std::string::npos);
    EXPECT_GT((*i)["solver_iterations"].get<int>(), 0);
    for (const char* key : {"max_displacement_mm", "max_von_mises_nodal_mpa", "min_safety_factor"})
      EXPECT_NEAR((*i)[key].get<double>(), d[key].get<double>(), 1e-7 * d[key].get<double>()) << key;
  }
#endif
}

TEST_F(Cli, AnalyzesABlockAndRefusesBadLoadCases) {
  orthocast::geometry::write_stl(dir_ / "block.stl", orthocast::test::box(10, 4, 2));
  const std::string fixed = R"({"plane": {"point": [0, 0, 0], "normal": [1, 0, 0]}})";
  const fs::path good = write("good.json", R"({"fixed": [)" + fixed + R"(], "pressure": [{"mpa": 1.0, "faces":
      {"plane": {"point": [10, 0, 0], "normal": [1, 0, 0]}}}], "mesh": {"max_edge_mm": 2}})");
  const fs::path out = dir_ / "fea";
  CliRun r = run("analyze " + (dir_ / "block.stl").string() + " --loads " + good.string() + " -o " +
                 out.string() + " --export-ccx");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"fea.json", "fea.vtu", "model.inp"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream json(out / "fea.json");
  const std::string text((std::istreambuf_iterator<char>(json)), {});
  for (const char* key :
       {"max_von_mises_gauss_mpa", "min_safety_factor", "equilibrium_error", "loaded_area_mm2"})
    EXPECT_NE(text.find(key), std::string::npos) << key;

  // Refined surface, finer at the loaded end, safety factor from the ball-averaged stress.
  const fs::path local =
      write("local.json", R"({"fixed": [)" + fixed + R"(], "pressure": [{"mpa": 1.0, "faces":
      {"plane": {"point": [10, 0, 0], "normal": [1, 0, 0]}}}], "mesh": {"max_edge_mm": 2, "surface": "refine",
      "local": [{"faces": {"box": {"min": [9, -1, -1], "max": [11, 5, 3]}}, "max_edge_mm": 0.5}]},
      "stress": {"safety_factor_basis": "ball_average", "average_radius_mm": 0.4}})");
  r = run("analyze " + (dir_ / "block.stl").string() + " --loads " + local.string() + " -o " +
          (dir_ / "fea_local").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json a = nlohmann::json::parse(std::ifstream(dir_ / "fea_local" / "fea.json"));
  const nlohmann::json b = nlohmann::json::parse(std::ifstream(out / "fea.json"));
  EXPECT_GT(a["mesh"]["nodes"].get<int>(), b["mesh"]["nodes"].get<int>());
  EXPECT_EQ(a["load_case"]["stress"]["safety_factor_basis"], "ball_average");
  EXPECT_NEAR(a["results"]["min_safety_factor"].get<double>(),
              35.0 / a["results"]["max_von_mises_averaged_mpa"].get<double>(), 1e-9);
  EXPECT_NEAR(b["results"]["min_safety_factor"].get<double>(),
              35.0 / b["results"]["max_von_mises_nodal_mpa"].get<double>(), 1e-9);
  EXPECT_NEAR(a["loads"]["loaded_area_mm2"].get<double>(), 8.0, 1e-9);

  struct Bad {
    std::string json, fragment;
  };
  const std::vector<Bad> bad = {
      {R"({"pressure": []})", "at least one \"fixed\""},
      {R"({"fixed": [{"sphere": {"center": [99, 99, 99], "radius_mm": 1}}], "pressure": [{"mpa": 1, "faces": )" +
           fixed + "}]}",
       "selects no triangle"},
      {R"({"fixed": [)" + fixed + "]}", "has no load"},
      {R"({"fixed": [)" + fixed + R"(], "mesh": {"max_edge": 2}})", "unknown key 'mesh.max_edge'"},
      {R"({"fixed": [{"cone": {}}]})", "must be one of"},
      {R"({"fixed": [)" + fixed + R"(], "mesh": {"surface": "fine"}})", "'mesh.surface' must be"},
      {R"({"fixed": [)" + fixed + R"(], "mesh": {"local": [{"faces": )" + fixed +
           R"(, "max_edge_mm": 0.5}]}})",
       "needs \"surface\": \"refine\""},
      {R"({"fixed": [)" + fixed + R"(], "stress": {"safety_factor_basis": "peak"}})",
       "'stress.safety_factor_basis' must be"},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const fs::path loads = write("bad" + std::to_string(i) + ".json", bad[i].json);
    const fs::path o = dir_ / ("bad_out" + std::to_string(i));
    const CliRun b =
        run("analyze " + (dir_ / "block.stl").string() + " --loads " + loads.string() + " -o " + o.string());
    EXPECT_EQ(b.exit_code, 2) << bad[i].json << ": " << b.err;
    EXPECT_NE(b.err.find(bad[i].fragment), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(o));
  }
  // An open surface is not a solid.
  orthocast::geometry::write_stl(dir_ / "tube.stl", orthocast::test::open_cylinder(5, 20, 12, 4));
  const CliRun open = run("analyze " + (dir_ / "tube.stl").string() + " --loads " + good.string() + " -o " +
                          (dir_ / "open_out").string());
  EXPECT_EQ(open.exit_code, 2) << open.err;
  EXPECT_NE(open.err.find("not a closed solid"), std::string::npos) << open.err;
}

TEST_F(Cli, OptimizeSaysPlainlyWhenNoDesignIsFeasible) {
  orthocast::geometry::write_stl(dir_ / "tube.stl", orthocast::test::open_cylinder(20, 80, 60, 40, 1e-3));
  const fs::path config = write("opt.json", R"({
    "clip": [{"point": [0, 0, 5], "normal": [0, 0, 1]}, {"point": [0, 0, 75], "normal": [0, 0, -1]}],
    "marker": [20, 0, 40], "margin_mm": [12, 12],
    "ventilation": {"hole_diameter_mm": 4, "holes_per_row": 6, "row_spacing_mm": 10},
    "remesh": {"target_edge_mm": 2.5, "iterations": 2}, "load": {"holes": 2}, "fea": {"max_edge_mm": 2.5},
    "optimize": {"min_safety_factor": 1000, "max_evaluations": 1, "coarse_max_edge_mm": 2.5,
                 "variables": {"hole_diameter_mm": [3, 6], "holes_per_row": [4, 8], "thickness_mm": [1.5, 3]}}})");
  const fs::path out = dir_ / "opt";
  const CliRun r = run("optimize " + (dir_ / "tube.stl").string() + " --config " + config.string() + " -o " +
                       out.string());
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.err.find("no design in the ranges is feasible (binding: min_safety_factor)"), std::string::npos)
      << r.err;
  for (const char* f : {"optimum.json", "history.csv", "report.md", "report.html"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

TEST_F(Cli, RefusesBadLoadCasesBeforeWritingAnything) {
  orthocast::geometry::write_stl(dir_ / "tube.stl", orthocast::test::open_cylinder(20, 80, 60, 40, 1e-3));
  const std::string base = R"({
    "clip": [{"point": [0, 0, 5], "normal": [0, 0, 1]}, {"point": [0, 0, 75], "normal": [0, 0, -1]}],
    "marker": [20, 0, 40], "margin_mm": [12, 12], "remesh": {"target_edge_mm": 2.5, "iterations": 2},
    "ventilation": {"hole_diameter_mm": 4, "holes_per_row": 6, "row_spacing_mm": 10}, )";
  const std::string tube = (dir_ / "tube.stl").string();
  expect_bad_input(tube, write("kind.json", base + R"("load_cases": [{"name": "a", "kind": "bend"}]})"),
                   "is not a load case kind");
  expect_bad_input(
      tube, write("zero.json", base + R"("load_cases": [{"name": "a", "kind": "rim_force", "force_n": 0,
                     "direction": "toward_marker"}]})"),
      "load_cases[0].force_n");
  expect_bad_input(
      tube, write("axial.json", base + R"("load_cases": [{"name": "a", "kind": "rim_force", "force_n": 9,
                     "direction": [0, 0.1, 1]}]})"),
      "within 25 degrees of the cast's axis");
  expect_bad_input(tube, write("rim.json", base + R"("proximal_rim": "third"})"), "'proximal_rim' must be");
}

// Any cast can be checked: a plain tube (no marker, so no holes or gap) under a rim force and a rim torque.
TEST_F(Cli, DesignAnalyzesACastWithoutHolesUnderRimCases) {
  orthocast::geometry::write_stl(dir_ / "tube.stl", orthocast::test::open_cylinder(20, 80, 60, 40, 1e-3));
  const std::string clip = R"("clip": [{"point": [0, 0, 5], "normal": [0, 0, 1]}, {"point": [0, 0, 75], "normal": [0, 0, -1]}],
    "remesh": {"target_edge_mm": 2.5, "iterations": 2}, "fea": {"max_edge_mm": 3.0})";
  const fs::path config = write("rim.json", "{" + clip + R"(, "load_cases": [
    {"name": "push", "kind": "rim_force", "force_n": 50, "direction": [1, 0, 0]},
    {"name": "twist", "kind": "rim_torque", "torque_nmm": 500}]})");
  const fs::path out = dir_ / "out";
  const CliRun r = run("design " + (dir_ / "tube.stl").string() + " --config " + config.string() + " -o " +
                       out.string() + " --analyze");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "fea.json");
  const nlohmann::json fea = nlohmann::json::parse(in);
  ASSERT_EQ(fea["cases"].size(), 2u);
  for (const auto& c : fea["cases"]) {
    EXPECT_GT(c["results"]["min_safety_factor"].get<double>(), 0) << c.dump();
    EXPECT_LT(c["results"]["equilibrium_error"].get<double>(), 1e-8) << c.dump();
    // Each case checked at its own hot spot: on a submodel, smaller than the whole tube's mesh.
    ASSERT_TRUE(c.contains("hot_spot_check")) << c["name"];
    EXPECT_EQ(c["hot_spot_check"]["method"], "on a submodel round the hot spot") << c["name"];
    EXPECT_LT(c["hot_spot_check"]["dofs"].get<double>(), fea["mesh"]["dofs"].get<double>()) << c["name"];
    EXPECT_NEAR(c["results"]["min_safety_factor_error"].get<double>(),
                std::abs(c["hot_spot_check"]["min_safety_factor"].get<double>() -
                         c["results"]["min_safety_factor"].get<double>()),
                1e-9)
        << c["name"];
  }
  EXPECT_EQ(fea["cases"][0]["name"], "push");
  EXPECT_EQ(fea["cases"][1]["name"], "twist");
  // Without a rim case there is nothing to analyse: one clear line.
  const fs::path plain = write("plain.json", "{" + clip + "}");
  const CliRun none = run("design " + (dir_ / "tube.stl").string() + " --config " + plain.string() + " -o " +
                          (dir_ / "none").string() + " --analyze");
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_NE(none.err.find("name cases on the rims in \"load_cases\" (\"rim_force\" or \"rim_torque\""), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir_ / "none"));
  // A hole_pressure case on a cast without holes is refused by name.
  fs::remove_all(out);
  const fs::path holes = write("holes.json", "{" + clip + R"(, "load_cases": [{"name": "press", "kind": "hole_pressure"}]})");
  expect_bad_input((dir_ / "tube.stl").string(), holes, "load case 'press' (hole_pressure)");
}

TEST_F(Cli, UsageErrorWithoutArguments) { EXPECT_NE(run("").exit_code, 0); }

}  // namespace
