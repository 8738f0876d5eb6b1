// Case description of a slidechain-sph run: one JSON case file plus one particle CSV (and
// optionally terrain polylines from which dummy wall particles are generated).
// Every key, its unit and default is listed in sph/README.md.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "slidechain_sph/rheology.hpp"

namespace slidechain::sph {

// Thrown for bad input; what() is one line naming the file, key and value.
struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class WallBC { NoSlip, FreeSlip, NavierSlip };
enum class ViscousSolver { Explicit, Implicit };

struct Polyline {
  std::vector<double> x, y;  // the fluid lies on the left of the direction of travel
};

struct Case {
  std::string source = "<memory>";  // file the case came from (for messages)
  // discretisation
  double dx = 0.0;          // particle spacing (m), required
  double h_factor = 1.5;    // h = h_factor * dx; support radius 2 h
  double end_time = 0.0;    // physical end time (s), required
  long max_steps = 0;       // 0: unlimited
  double gx = 0.0, gy = -9.81;
  // weakly compressible fluid
  double sound_speed = 0.0;  // c0 (m/s); 0: 10 sqrt(2 |g| H) with H the initial fluid height
  double eos_gamma = 7.0;
  double delta = 0.1;        // delta-SPH density diffusion coefficient
  bool tension_cutoff = false;  // true: p = max(p_EOS, 0) for fluid and walls (a cohesionless mass)
  double density_floor = 0.0;   // > 0: rho >= density_floor * rho0 after every density update (0: off)
  double artificial_viscosity = 0.0;  // Monaghan alpha (0: off), fluid-fluid pairs
  // viscosity of a fluid pair in the viscous term: false ("arithmetic", Morris et al. 1997) mu_i + mu_j;
  // true ("harmonic") 4 mu_i mu_j / (mu_i + mu_j), the same for equal viscosities, but bounded by
  // twice the smaller one where a plug at the cap meets a sheared layer
  bool harmonic_viscosity = false;
  double cfl = 0.25, force_factor = 0.25, viscous_factor = 0.125;
  ViscousSolver viscous_solver = ViscousSolver::Implicit;
  double cg_tolerance = 1e-8;
  int cg_max_iterations = 500;
  bool init_hydrostatic = true;
  // material
  RheologyParams rheology;
  bool density_eq16 = false;  // false: rho0 for every particle; true: eq. 16 from each S
  double rho0 = 1000.0, rho_p = 2650.0, rho_water = 1000.0, porosity = 0.4;
  double saturation = 0.0;    // S for particles whose CSV has no S column
  // walls
  WallBC wall_bc = WallBC::NoSlip;
  double slip_length = 0.0;   // Navier slip length l_s (m)
  std::vector<Polyline> polylines;
  int wall_layers = 0;        // 0: ceil(2 h / dx)
  double wall_clearance = 0.25;  // non-penetration guard of polyline walls, in dx (0: off)
  double wall_friction = 0.0;    // Coulomb coefficient of the bed: on the dummies' pressure force and the guard's impact (0: off)
  // domain
  bool periodic_x = false;
  double periodic_x0 = 0.0, periodic_x1 = 0.0;
  bool has_domain = false;
  double domain[4] = {0, 0, 0, 0};  // xmin, xmax, ymin, ymax; particles leaving it are removed
  // output and stopping
  double frame_interval = 0.0;   // s; 0: first and last frame only
  // extra frames at these times (s, increasing): written at the first step that reaches each
  // (so within one time step after it); the frame's TimeValue is the time actually written
  std::vector<double> frame_times;
  double series_interval = 0.0;  // s; 0: every step
  double deposit_bin = 0.0;      // m; 0: dx
  bool front_positive_x = true;
  // the front: the position along the travel direction beyond which this fraction of the mass
  // lies (0: the farthest particle). A mass fraction keeps a few spray particles gliding ahead
  // of the deposit from defining the runout.
  double front_mass_fraction = 0.0;
  double stop_ke_fraction = 0.0;  // 0: off
  double stop_hold_time = 0.5;    // s
  bool has_front_limit = false;   // stop.front_limit: stop once the front passes this x (the end
  double front_limit = 0.0;       // of a bed that is too short: the caller extends it and reruns)
  double stop_min_time = 0.0;     // s
  std::string particles_file;     // resolved path
};

struct InputParticles {
  // fluid
  std::vector<double> x, y, u, v, S, p;
  bool has_p = false;
  // walls given as particles
  std::vector<double> wx, wy, wnx, wny, wdist;
  bool walls_have_normals = false;
};

Case load_case(const std::string& path, bool need_particles = true);  // throws CaseError
Case parse_case(const std::string& json_text, const std::string& source, const std::string& base_dir);
InputParticles read_particles(const std::string& path, const Case& c);  // throws CaseError
Polyline read_polyline(const std::string& path);                        // throws CaseError

// Dummy wall particles on the lattice x0 + (i + 1/2) dx, y0 + (j + 1/2) dx that lie within
// `layers` dx behind any polyline (on its right-hand side). Outward normal (into the fluid)
// and distance to the wall surface are returned for each.
void generate_wall_particles(const std::vector<Polyline>& lines, double dx, int layers, bool periodic,
                             double px0, double px1, std::vector<double>& x, std::vector<double>& y,
                             std::vector<double>& nx, std::vector<double>& ny, std::vector<double>& dist);

}  // namespace slidechain::sph
