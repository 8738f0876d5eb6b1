// The time loop of slidechain-sph (Solver::run): steps to end_time or a stop criterion and
// decides when the writers of output.hpp run (frames, series rows, deposit, metrics).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "slidechain_sph/output.hpp"
#include "slidechain_sph/solver.hpp"

namespace slidechain::sph {

namespace fs = std::filesystem;

RunSummary Solver::run(const std::string& outdir, bool progress) {
  using clock = std::chrono::steady_clock;
  const bool write = !outdir.empty();
  std::ofstream series;
  if (write) {
    fs::create_directories(fs::path(outdir) / "frames");
    series.open((fs::path(outdir) / "series.csv").string());
    if (!series) throw std::runtime_error("cannot write " + outdir + "/series.csv");
    series << std::setprecision(10) << "t,kinetic_energy,front,max_height,dt\n";
  }
  RunSummary r;
  r.front_initial = front();
  int frame = 0;
  double last_frame_t = -1;
  auto write_frame = [&]() {
    if (!write || t_ == last_frame_t) return;
    last_frame_t = t_;
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05d.vtu", frame++);
    write_vtu((fs::path(outdir) / "frames" / name).string(), *this);
  };
  double last_row_t = -1;
  auto write_row = [&](double ke) {
    if (t_ == last_row_t) return;
    last_row_t = t_;
    if (write) series << t_ << ',' << ke << ',' << front() << ',' << max_height() << ',' << dt_ << '\n';
  };
  const auto t0 = clock::now();
  auto last_print = t0;
  double ke = kinetic_energy();
  r.ke_peak = ke;
  write_row(ke);
  write_frame();
  double next_frame = c_.frame_interval > 0 ? c_.frame_interval : 1e300;
  size_t next_listed = 0;  // output.frame_times: the first listed time not yet written
  while (next_listed < c_.frame_times.size() && c_.frame_times[next_listed] <= t_ + 1e-12) ++next_listed;
  double next_row = c_.series_interval;
  double below_since = -1;
  long particle_steps = 0;
  r.stop_reason = "end_time";
  try {
    while (t_ < c_.end_time * (1 - 1e-12)) {
      if (c_.max_steps > 0 && steps_ >= c_.max_steps) { r.stop_reason = "max_steps"; break; }
      if (f_.size() == 0) { r.stop_reason = "no_particles"; break; }
      particle_steps += static_cast<long>(f_.size());
      step();
      ke = kinetic_energy();
      r.ke_peak = std::max(r.ke_peak, ke);
      if (t_ >= next_row - 1e-12) {
        write_row(ke);
        if (c_.series_interval > 0) while (next_row <= t_ + 1e-12) next_row += c_.series_interval;
      }
      if (t_ >= next_frame - 1e-12) {
        write_frame();
        while (next_frame <= t_ + 1e-12) next_frame += c_.frame_interval;
      }
      if (next_listed < c_.frame_times.size() && t_ >= c_.frame_times[next_listed] - 1e-12) {
        write_frame();  // no-op when the interval frame above was written at this step
        while (next_listed < c_.frame_times.size() && c_.frame_times[next_listed] <= t_ + 1e-12) ++next_listed;
      }
      if (c_.stop_ke_fraction > 0 && t_ >= c_.stop_min_time) {
        if (ke < c_.stop_ke_fraction * r.ke_peak) {
          if (below_since < 0) below_since = t_;
          if (t_ - below_since >= c_.stop_hold_time) { r.stop_reason = "ke_below_fraction"; break; }
        } else {
          below_since = -1;
        }
      }
      // every 10 steps (the mass-fraction front sorts the particles): a front past the end of
      // the bed means the bed is too short, and the rest of the run would be wasted
      if (c_.has_front_limit && steps_ % 10 == 0) {
        const double fr = front();
        if (c_.front_positive_x ? fr > c_.front_limit : fr < c_.front_limit) {
          r.stop_reason = "front_limit";
          break;
        }
      }
      const auto now = clock::now();
      if (progress && std::chrono::duration<double>(now - last_print).count() > 2.0) {
        last_print = now;
        const double wall = std::chrono::duration<double>(now - t0).count();
        std::fprintf(stderr, "slidechain-sph: t = %.4f / %.4f s (%3.0f%%) step %ld dt %.3e KE %.4e N %zu %.2f Mps/s\n",
                     t_, c_.end_time, 100 * t_ / c_.end_time, steps_, dt_, ke, f_.size(),
                     particle_steps / wall * 1e-6);
      }
    }
  } catch (const NumericalError& e) {
    r.stop_reason = "nan";
    r.steps = steps_;
    r.wall_time_s = std::chrono::duration<double>(clock::now() - t0).count();
    r.t_end = t_;
    // the run has already failed: the values that are not finite are left out of metrics.json
    if (write) (void)write_metrics((fs::path(outdir) / "metrics.json").string(), *this, r, 0.0);
    throw;
  }
  r.steps = steps_;
  r.wall_time_s = std::chrono::duration<double>(clock::now() - t0).count();
  r.t_end = t_;
  r.front_final = front();
  r.runout = c_.front_positive_x ? r.front_final - r.front_initial : r.front_initial - r.front_final;
  r.ke_final = ke;
  r.cg_iterations = cg_iters_total_;
  const double pss = r.wall_time_s > 0 ? particle_steps / r.wall_time_s : 0.0;
  if (write) {
    write_frame();
    write_row(ke);
    write_deposit((fs::path(outdir) / "deposit.csv").string(), *this, c_.deposit_bin > 0 ? c_.deposit_bin : dx_);
    const std::string metrics = (fs::path(outdir) / "metrics.json").string();
    const std::string left_out = write_metrics(metrics, *this, r, pss);
    // e.g. the front once every particle has left the domain (stop_reason no_particles)
    if (!left_out.empty()) throw NumericalError(metrics + ": values that are not finite, left out: " + left_out);
  }
  if (progress)
    std::fprintf(stderr, "slidechain-sph: done, %s at t = %.4f s, %ld steps, %.2f s wall, %.2f Mps/s\n",
                 r.stop_reason.c_str(), t_, steps_, r.wall_time_s, pss * 1e-6);
  return r;
}

}  // namespace slidechain::sph
