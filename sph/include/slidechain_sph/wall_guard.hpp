#pragma once
// Non-penetration guard for polyline walls: the exact signed distance of a fluid particle to
// the terrain polylines (nearest segment, pseudo-normal at shared vertices), and the kinematic
// correction of a particle that came closer than `clearance` to the wall surface or crossed it.
//
// Why: dummy wall particles repel fluid only through pressure. A fast, sparse spray whose
// density sits below rho0 (free surface, or a tension cut-off) carries no pressure and can pass
// through a few layers of wall particles in one impact; once behind the surface the wall no
// longer acts on it and it falls out of the domain. The guard is the last line: it moves such a
// particle back to `clearance` in front of the surface along the normal and removes its velocity
// into the wall (an inelastic impact), and it counts every correction (metrics.json). With a
// friction coefficient mu the impact is a Coulomb contact: the tangential velocity loses
// min(|u_t|, mu |u_n|), |u_n| the normal velocity removed. A sheet one or two particles thick
// resting on the guard (no pressure under a tension cut-off, so no frictional stress from the
// rheology) then slides with the basal friction mu g cos(theta) instead of gliding freely.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "slidechain_sph/case.hpp"

namespace slidechain::sph {

class WallGuard {
 public:
  // Segments of every polyline, bucketed into square cells of `cell` (>= the largest distance
  // that is ever queried) over [x0, x1] x [y0, y1].
  void build(const std::vector<Polyline>& lines, double cell, double x0, double x1, double y0, double y1);
  bool empty() const { return ax_.empty(); }
  // Signed distance of (px, py) to the wall surface (> 0 on the fluid side), with the nearest
  // point (cx, cy) and the unit direction (nx, ny) from it into the fluid. false when no segment
  // lies within one cell of the point or the nearest point is the open end of a polyline (fluid
  // running off the end of a terrain falls freely).
  bool distance(double px, double py, double& s, double& cx, double& cy, double& nx, double& ny) const;
  // Corrects particle i (position and velocity) when it lies less than `clearance` in front of
  // the surface or behind it, with Coulomb friction `friction` on the impact (0: tangentially
  // free). Returns true when it moved the particle.
  bool correct(double& x, double& y, double& u, double& v, double clearance, double friction = 0.0) const;

 private:
  std::vector<double> ax_, ay_, bx_, by_, nx_, ny_;  // segments and their unit left normals
  std::vector<int32_t> prev_, next_;                  // adjacent segment in the polyline (-1: open end)
  double x0_ = 0, y0_ = 0, cell_ = 1;
  long ncx_ = 0, ncy_ = 0;
  std::vector<int32_t> start_, items_;                // CSR: segments overlapping each cell
};

}  // namespace slidechain::sph
