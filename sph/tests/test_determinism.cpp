// Same input gives byte-identical series.csv and deposit.csv; sums use fixed blocks, so the
// output does not depend on the thread count either.
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cases.hpp"

using namespace slidechain::sph;
namespace fs = std::filesystem;

static std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

static fs::path run_once(const std::string& tag, int threads) {
  const fs::path out = fs::temp_directory_path() / ("slidechain_sph_det_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  omp_set_num_threads(threads);
  auto b = cases::dam_break(0.05, 0.15);
  b.c.rheology.law = RheologyLaw::BinghamBiviscous;  // exercise the implicit viscous solver
  b.c.rheology.mu_B = 1.0;
  b.c.rheology.tau_y = 20.0;
  b.c.rheology.M = 1e3;
  b.c.rheology.mu_max = 1e4;
  b.c.viscous_solver = ViscousSolver::Implicit;
  b.c.frame_interval = 0.1;
  Solver s(b.c, b.in);
  s.run(out.string(), false);
  return out;
}

TEST(Determinism, SameInputSameBytes) {
  const fs::path a = run_once("a", 2), b = run_once("b", 2), c = run_once("c", 1);
  const std::string sa = slurp(a / "series.csv");
  EXPECT_GT(sa.size(), 100u);
  EXPECT_EQ(sa, slurp(b / "series.csv"));
  EXPECT_EQ(slurp(a / "deposit.csv"), slurp(b / "deposit.csv"));
  EXPECT_EQ(slurp(a / "frames" / "frame_00001.vtu"), slurp(b / "frames" / "frame_00001.vtu"));
  EXPECT_EQ(sa, slurp(c / "series.csv")) << "thread count changed the result";
  EXPECT_TRUE(fs::exists(a / "metrics.json"));
  for (auto& p : {a, b, c}) fs::remove_all(p);
}

TEST(Determinism, NonFiniteStateStopsTheRun) {
  auto b = cases::dam_break(0.1, 0.05);
  b.in.u[7] = std::nan("");
  Solver s(b.c, b.in);
  const fs::path out = fs::temp_directory_path() / ("slidechain_sph_nan_" + std::to_string(::getpid()));
  EXPECT_THROW(s.run(out.string(), false), NumericalError);
  const std::string m = slurp(out / "metrics.json");
  EXPECT_NE(m.find("\"stop_reason\": \"nan\""), std::string::npos);
  // still valid JSON: the kinetic energy, NaN from the first step, is left out
  const auto j = nlohmann::json::parse(m);
  EXPECT_FALSE(j.contains("peak_ke"));
  EXPECT_EQ(j.at("steps"), 0);
  fs::remove_all(out);
}

TEST(Determinism, NonFiniteMetricFailsTheRun) {
  // every particle outside the domain: no front, so front_* and runout are NaN
  auto b = cases::dam_break(0.1, 0.05);
  b.c.has_domain = true;
  b.c.domain[0] = 10; b.c.domain[1] = 11; b.c.domain[2] = 10; b.c.domain[3] = 11;
  Solver s(b.c, b.in);
  const fs::path out = fs::temp_directory_path() / ("slidechain_sph_nofront_" + std::to_string(::getpid()));
  std::string what;
  try {
    s.run(out.string(), false);
  } catch (const NumericalError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("metrics.json: values that are not finite, left out: front_initial = nan"), std::string::npos)
      << what;
  EXPECT_NE(what.find("runout = nan"), std::string::npos) << what;
  const auto j = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_EQ(j.at("stop_reason"), "no_particles");
  EXPECT_FALSE(j.contains("front_final"));
  EXPECT_EQ(j.at("t_end"), 0);
  fs::remove_all(out);
}
