// Verification cases shared by the ctest programs (built in memory, no files).
#pragma once
#include <vector>

#include "slidechain_sph/case.hpp"
#include "slidechain_sph/solver.hpp"

namespace slidechain::sph::cases {

struct Built {
  Case c;
  InputParticles in;
};

// Fluid block [x0, x0 + w] x [y0, y0 + h] on the lattice (i + 1/2) dx.
void fill_block(InputParticles& in, double dx, double x0, double y0, double w, double h, double S = 0.0);

// Still water of depth H in a tank of width W (walls from a polyline), free-slip walls.
Built hydrostatic_tank(double dx, double W, double H);

// Martin & Moyce: column a x 2a (a = 1 m) against the left wall of a 4 m x 4 m tank.
Built dam_break(double dx, double end_time);

// Plane Poiseuille flow between no-slip walls at y = 0 and y = width, periodic in x over
// [0, length), driven by a body force gx (m/s2).
Built poiseuille(double dx, double width, double length, double gx, double c0, double end_time,
                 const RheologyParams& rheo);

struct MartinMoyceError {
  double front_rms = 0;     // relative RMS of Z for T <= T_max
  double height_rms = 0;    // relative RMS of H / (2 a) for the tau points reached
  int front_points = 0, height_points = 0;
};
// Linear interpolation of f(t) at tq (t increasing; clamped to the ends).
double interp(const std::vector<double>& t, const std::vector<double>& f, double tq);

MartinMoyceError martin_moyce_error(const std::vector<double>& t, const std::vector<double>& front,
                                    const std::vector<double>& height, double a, double g, double T_max);

}  // namespace slidechain::sph::cases
