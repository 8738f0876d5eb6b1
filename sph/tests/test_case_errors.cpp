// Bad input gives one clear message naming the key and value.
#include <gtest/gtest.h>

#include "slidechain_sph/case.hpp"

using namespace slidechain::sph;

static std::string error_of(const std::string& json) {
  try {
    parse_case(json, "case.json", ".");
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

// the keys a valid case needs
static const std::string ok = R"("dx": 0.05, "end_time": 1.0, "rheology": "newtonian", "rheology_coeffs": {"mu": 0.001})";

TEST(CaseErrors, NamesTheKeyAndValue) {
  EXPECT_EQ(error_of("{" + ok + "}"), "");
  EXPECT_NE(error_of(R"({"dx": 0.05, "end_time": 1, "rheology": "honey"})").find("key 'rheology' = 'honey'"), std::string::npos);
  EXPECT_NE(error_of(R"({"end_time": 1, "rheology": "newtonian", "rheology_coeffs": {"mu": 1}})").find("key 'dx' is missing"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"dx": -0.05, "end_time": 1, "rheology": "newtonian", "rheology_coeffs": {"mu": 1}})").find("key 'dx' = -0.05"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"dx": 0.05, "end_time": 1, "rheology": "newtonian"})").find("rheology_coeffs.mu' is missing"),
            std::string::npos);
  EXPECT_NE(error_of("{" + ok + R"(, "walls": {"boundary": "sticky"}})").find("walls.boundary' = 'sticky'"), std::string::npos);
  EXPECT_NE(error_of("{" + ok + R"(, "typo_key": 1})").find("'typo_key' is not a known key"), std::string::npos);
  EXPECT_NE(error_of("{" + ok + R"(, "walls": {"boundary": "navier_slip"}})").find("walls.slip_length"), std::string::npos);
  EXPECT_NE(error_of("{" + ok + R"(, "walls": {"friction": 3}})").find("walls.friction' = 3"), std::string::npos);
  EXPECT_NE(error_of("{" + ok + R"(, "viscosity_mean": "geometric"})").find("viscosity_mean' = 'geometric'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"dx": 0.05, "end_time": 1, "rheology": "bingham_biviscous", "rheology_coeffs": {"mu_B": 1, "tau_y": -3}})")
                .find("rheology_coeffs.tau_y' = -3"),
            std::string::npos);
  EXPECT_NE(error_of("{ \"dx\": 0.05,, }").find("JSON parse error"), std::string::npos);
}

TEST(CaseErrors, StrictJson) {
  // not JSON numbers (strtod would take each): a parse error naming the line and column
  auto with_dx = [](const std::string& dx) {
    return error_of(R"({"dx": )" + dx + R"(, "end_time": 1, "rheology": "newtonian", "rheology_coeffs": {"mu": 1}})");
  };
  for (const std::string bad : {"nan", "NaN", "inf", "-Infinity", "0x10", "+1", ".5", "05"}) {
    const std::string e = with_dx(bad);
    EXPECT_EQ(e.rfind("case.json: JSON parse error at line 1, column ", 0), 0u) << bad << ": " << e;
  }
  EXPECT_EQ(with_dx("1e400"), "case.json: JSON parse error: number overflow parsing '1e400'");
  EXPECT_NE(error_of("{\n  \"dx\": nan}").find("at line 2, column"), std::string::npos);
  EXPECT_NE(error_of("{" + ok + "} x").find("JSON parse error"), std::string::npos);
  // \u escapes are decoded to UTF-8 (key names, choices, file names)
  const Case c = parse_case("{" + ok + R"(, "viscous_solver": "expl\u0069cit", "particles": "d\u00e9p\u00f4t.csv"})",
                            "case.json", "/cases");
  EXPECT_EQ(c.viscous_solver, ViscousSolver::Explicit);
  EXPECT_EQ(c.particles_file, "/cases/d\xc3\xa9p\xc3\xb4t.csv");
  EXPECT_NE(error_of("{" + ok + R"(, "caf\u00e9": 1})").find("key 'caf\xc3\xa9' is not a known key"), std::string::npos);
  // a lone surrogate is no character; \u0000 would cut a file name short
  EXPECT_NE(error_of("{" + ok + R"(, "particles": "p\ud800.csv"})").find("JSON parse error"), std::string::npos);
  EXPECT_NE(error_of("{" + ok + R"(, "particles": "p.csv\u0000.txt"})").find("key 'particles' must be a file name"),
            std::string::npos);
}

TEST(CaseErrors, ParsesAFullCase) {
  Case c = parse_case(R"({"dx": 0.02, "h_factor": 1.3, "end_time": 2, "gravity": [0, -9.81],
    "rheology": "saturation_power_law", "rheology_coeffs": {"d_p": 0.0025, "rho_p": 2625, "p_min": 50, "mu_max": 500},
    "density": {"model": "bulk_eq16", "rho_p": 2625, "rho_water": 1000, "porosity": 0.4},
    "walls": {"boundary": "navier_slip", "slip_length": 0.009, "polylines": [[[0, 1], [0, 0], [5, 0]]]},
    "output": {"frame_interval": 0.1, "series_interval": 0.01, "front_direction": "+x"},
    "stop": {"ke_fraction": 0.01, "hold_time": 0.2}, "viscous_solver": "implicit"})",
                      "case.json", ".");
  EXPECT_EQ(c.rheology.law, RheologyLaw::SaturationPowerLaw);
  EXPECT_DOUBLE_EQ(c.rheology.mu_max, 500);
  EXPECT_TRUE(c.density_eq16);
  EXPECT_EQ(c.wall_bc, WallBC::NavierSlip);
  EXPECT_EQ(c.polylines.size(), 1u);
  EXPECT_DOUBLE_EQ(c.stop_ke_fraction, 0.01);
}

TEST(CaseErrors, GeneratedWallsHaveNormalsAndDistances) {
  Polyline p;
  p.x = {0, 0, 2};
  p.y = {1, 0, 0};
  std::vector<double> x, y, nx, ny, d;
  generate_wall_particles({p}, 0.1, 3, false, 0, 0, x, y, nx, ny, d);
  ASSERT_GT(x.size(), 50u);
  for (size_t k = 0; k < x.size(); ++k) {
    EXPECT_TRUE(x[k] < 0 || y[k] < 0);
    EXPECT_LT(d[k], 0.3);
    if (x[k] > 0.05 && x[k] < 1.9) {  // under the floor: normal points up
      EXPECT_NEAR(ny[k], 1.0, 1e-12);
      EXPECT_NEAR(d[k], -y[k], 1e-12);
    }
  }
}
