#include "cases.hpp"

#include <cmath>

namespace slidechain::sph::cases {

void fill_block(InputParticles& in, double dx, double x0, double y0, double w, double h, double S) {
  const int nx = static_cast<int>(std::lround(w / dx)), ny = static_cast<int>(std::lround(h / dx));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      in.x.push_back(x0 + (i + 0.5) * dx);
      in.y.push_back(y0 + (j + 0.5) * dx);
      in.u.push_back(0);
      in.v.push_back(0);
      in.S.push_back(S);
      in.p.push_back(0);
    }
}

static Polyline tank(double W, double Ht) {
  Polyline p;
  p.x = {0, 0, W, W};
  p.y = {Ht, 0, 0, Ht};
  return p;
}

Built hydrostatic_tank(double dx, double W, double H) {
  Built b;
  b.c.dx = dx;
  b.c.end_time = 1.0;
  b.c.rheology.law = RheologyLaw::Newtonian;
  b.c.rheology.mu = 1e-3;
  b.c.wall_bc = WallBC::FreeSlip;
  b.c.polylines.push_back(tank(W, 1.5 * H));
  fill_block(b.in, dx, 0, 0, W, H);
  return b;
}

Built dam_break(double dx, double end_time) {
  Built b;
  b.c.dx = dx;
  b.c.end_time = end_time;
  b.c.rheology.law = RheologyLaw::Newtonian;
  b.c.rheology.mu = 1e-3;
  b.c.wall_bc = WallBC::FreeSlip;
  b.c.polylines.push_back(tank(4.0, 4.0));
  b.c.viscous_solver = ViscousSolver::Explicit;  // water: the viscous step limit is irrelevant
  b.c.artificial_viscosity = 0.1;                // as PySPH's dam_break_2d (alpha = 0.1)
  fill_block(b.in, dx, 0, 0, 1.0, 2.0);
  return b;
}

Built poiseuille(double dx, double width, double length, double gx, double c0, double end_time,
                 const RheologyParams& rheo) {
  Built b;
  b.c.dx = dx;
  b.c.end_time = end_time;
  b.c.gx = gx;
  b.c.gy = 0;
  b.c.sound_speed = c0;
  b.c.rheology = rheo;
  b.c.wall_bc = WallBC::NoSlip;
  b.c.periodic_x = true;
  b.c.periodic_x0 = 0;
  b.c.periodic_x1 = length;
  b.c.init_hydrostatic = false;
  Polyline bottom, top;
  bottom.x = {-1, length + 1}; bottom.y = {0, 0};
  top.x = {length + 1, -1}; top.y = {width, width};
  b.c.polylines = {bottom, top};
  fill_block(b.in, dx, 0, 0, length, width);
  return b;
}

double interp(const std::vector<double>& t, const std::vector<double>& f, double tq) {
  if (tq <= t.front()) return f.front();
  for (size_t k = 1; k < t.size(); ++k)
    if (t[k] >= tq) {
      const double w = (tq - t[k - 1]) / (t[k] - t[k - 1]);
      return (1 - w) * f[k - 1] + w * f[k];
    }
  return f.back();
}

MartinMoyceError martin_moyce_error(const std::vector<double>& t, const std::vector<double>& front,
                                    const std::vector<double>& height, double a, double g, double T_max) {
  // ../shared/REFERENCES.md (Martin & Moyce 1952, n^2 = 2)
  static const double T[] = {0.832, 1.219, 1.997, 2.547, 3.345, 4.034, 4.418, 5.091, 5.685};
  static const double Z[] = {1.217, 1.474, 2.292, 2.995, 4.134, 4.944, 5.881, 6.980, 7.945};
  static const double tau[] = {0.56, 0.93, 1.28, 1.66, 2.00, 2.45, 3.06, 4.20};
  static const double Hn[] = {0.94, 0.83, 0.72, 0.61, 0.50, 0.39, 0.28, 0.17};
  MartinMoyceError e;
  double s = 0;
  for (int k = 0; k < 9; ++k) {
    if (T[k] > T_max) continue;
    const double tk = T[k] / std::sqrt(2 * g / a);
    if (tk > t.back() + 1e-9) continue;
    const double z = interp(t, front, tk) / a;
    s += std::pow((z - Z[k]) / Z[k], 2);
    ++e.front_points;
  }
  e.front_rms = e.front_points ? std::sqrt(s / e.front_points) : NAN;
  s = 0;
  for (int k = 0; k < 8; ++k) {
    const double tk = tau[k] / std::sqrt(g / a);
    if (tk > t.back() + 1e-9) continue;
    const double hn = interp(t, height, tk) / (2 * a);
    s += std::pow((hn - Hn[k]) / Hn[k], 2);
    ++e.height_points;
  }
  e.height_rms = e.height_points ? std::sqrt(s / e.height_points) : NAN;
  return e;
}

}  // namespace slidechain::sph::cases
