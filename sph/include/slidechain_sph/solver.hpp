// Weakly compressible SPH solver (2D) of slidechain-sph.
//  - Wendland C2 kernel, h = h_factor dx, support 2 h (kernel.hpp).
//  - Continuity equation with delta-SPH density diffusion (Molteni & Colagrossi 2009) whose
//    hydrostatic part is removed as in Fourtakas et al. (2019, Comput. Fluids 190, 346).
//  - Tait equation of state p = B ((rho / rho0)^gamma - 1), B = c0^2 rho0 / gamma.
//  - Dummy-particle walls of Adami, Hu & Adams (2012, J. Comput. Phys. 231, 7057): wall
//    pressure extrapolated from the fluid with the hydrostatic correction; ghost velocities for
//    no-slip, free-slip and Navier slip length.
//  - Viscous term of Morris, Fox & Zhu (1997) with a per-particle apparent viscosity from the
//    rheology law (rheology.hpp) and the shear rate of the SPH velocity gradient.
//  - Kick-drift-kick (velocity Verlet) time stepping with one force evaluation per step; the
//    viscous term either explicit or split off and integrated by backward Euler (matrix-free
//    Jacobi-preconditioned conjugate gradients), which removes the viscous time-step limit.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "slidechain_sph/case.hpp"
#include "slidechain_sph/wall_guard.hpp"
#include "slidechain_sph/kernel.hpp"
#include "slidechain_sph/neighbours.hpp"
#include "slidechain_sph/pool.hpp"

namespace slidechain::sph {

struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FluidArrays {
  std::vector<double> x, y, u, v, rho, p, mu, gd, S, rho0, m, ax, ay, drho;
  std::vector<double> V, P, rr;  // derived: volume m / rho, p / rho^2, rho / rho0 (kept in step with rho)
  std::vector<int32_t> id;
  size_t size() const { return x.size(); }
};

struct WallArrays {
  std::vector<double> x, y, nx, ny, dist, p, rho, ug, vg;
  std::vector<double> pr;  // derived: p / rho
  size_t size() const { return x.size(); }
};

struct RunSummary {
  long steps = 0;
  double wall_time_s = 0, t_end = 0;
  double runout = 0, front_initial = 0, front_final = 0;
  double ke_final = 0, ke_peak = 0;
  std::string stop_reason;
  long cg_iterations = 0;
};

struct PairF {  // one neighbour of a fluid particle
  int32_t j;
  float dx, dy, F;  // r_i - r_j (minimum image) and (dW/dr) / r
};

class Solver {
 public:
  Solver(const Case& c, const InputParticles& in);

  void step();
  // Runs to end_time (or stop) and writes frames/, series.csv, deposit.csv, metrics.json into
  // outdir when it is not empty. Throws NumericalError on NaN (after writing metrics.json).
  RunSummary run(const std::string& outdir, bool progress);

  double time() const { return t_; }
  long steps() const { return steps_; }
  double dt_last() const { return dt_; }
  double kinetic_energy() const;
  double front() const;       // front_at(output.front_mass_fraction)
  // the x beyond which `fraction` of the mass lies (+ dx/2 along the travel direction);
  // fraction 0: max x + dx/2 (or min x - dx/2 for front_direction -x), the farthest particle
  double front_at(double fraction) const;
  double max_height() const;  // max y + dx/2
  double c0() const { return c0_; }
  double h() const { return kernel_.h; }
  const FluidArrays& fluid() const { return f_; }
  const WallArrays& walls() const { return w_; }
  const Case& config() const { return c_; }
  long cg_iterations() const { return cg_iters_total_; }
  // Neighbour lists of the current step (for tests): sorted (i, j) fluid-fluid pairs and
  // (i, wall) fluid-wall pairs, and how often the Verlet lists were built.
  std::vector<std::pair<int, int>> fluid_pairs() const;
  std::vector<std::pair<int, int>> wall_pairs() const;
  long verlet_builds() const { return verlet_.builds(); }
  double verlet_skin() const { return verlet_.skin(); }

 private:
  void build_neighbours();
  void build_verlet();
  int fluid_row(size_t i, double* r2b);
  void wall_velocity(const std::vector<double>& u, const std::vector<double>& v);
  void continuity_and_shear();
  void update_state(double dt);
  void wall_pressure();
  void momentum(bool with_viscous);
  template <bool Viscous>
  void momentum_impl();
  void implicit_viscous(double dt);
  double choose_dt() const;
  void remove_escaped();
  void check_finite() const;

  Case c_;
  WendlandC2 kernel_;
  double dx_, R_, c0_, eta2_;
  Grid grid_;
  CellList fluid_cells_, wall_cells_;
  FluidArrays f_;
  WallArrays w_;
  bool walls_have_normals_ = true;
  // Verlet lists (candidates within R + skin) and the pair lists of the step (within R; the
  // fluid ones with the Verlet lists' stride, the wall -> fluid ones with their own)
  VerletLists verlet_;
  int cap_wf_ = 48;
  int stride_ff_ = 65, stride_fw_ = 41, stride_wf_ = 49;  // cap + 1 (a spare slot per list)
  std::vector<PairF> ff_, fw_, wf_;
  std::vector<int32_t> nff_, nfw_, nwf_;
  std::vector<int32_t> active_walls_;
  std::vector<float> wf_W_, fw_W_;  // kernel values W of the wall pairs
  std::vector<int32_t> wall_slot_;  // wall -> index in active_walls_ (-1: inactive)
  std::vector<double> kff_, kfw_;  // implicit viscous pair coefficients
  double t_ = 0, dt_ = 0;
  long steps_ = 0, removed_ = 0;
  double removed_mass_ = 0;   // mass of the particles that left the domain
  WallGuard guard_;           // non-penetration of the polyline walls
  long wall_corrections_ = 0; // particles it moved back in front of the wall, all steps
  double density_ratio_min_ = 1e300;  // min of rho / rho0 before the floor, all particles and steps
  long density_floor_hits_ = 0;       // particle-updates the density floor raised, all steps
  long cg_iters_total_ = 0;
  bool initialised_ = false;
  std::vector<double> tmp_;
  std::vector<std::vector<double>> scratch_;
  std::vector<int32_t> perm_tmp_;
  std::unique_ptr<WorkPool> pool_;           // threads: OMP_NUM_THREADS (omp_get_max_threads())
  std::vector<std::vector<double>> r2buf_;   // per pool thread: r^2 of the candidates

 public:
  long removed() const { return removed_; }
  long wall_corrections() const { return wall_corrections_; }
  double density_ratio_min() const { return density_ratio_min_; }
  long density_floor_hits() const { return density_floor_hits_; }
};

// Deterministic sum independent of the thread count: fixed blocks summed in order.
double block_sum(size_t n, const double* a);

}  // namespace slidechain::sph
