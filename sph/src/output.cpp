#include "slidechain_sph/output.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>

#include <nlohmann/json.hpp>

namespace slidechain::sph {

void write_vtu(const std::string& path, const Solver& s) {
  const FluidArrays& f = s.fluid();
  const size_t n = f.size();
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  o << std::setprecision(9);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<UnstructuredGrid>\n<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
       "format=\"ascii\">"
    << s.time() << "</DataArray></FieldData>\n"
    << "<Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n<Points>\n"
    << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << f.x[i] << ' ' << f.y[i] << " 0\n";
  o << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << i << '\n';
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << i + 1 << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << "1\n";
  o << "</DataArray>\n</Cells>\n<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  o << "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << f.u[i] << ' ' << f.v[i] << " 0\n";
  o << "</DataArray>\n";
  auto scalar = [&](const char* name, const std::vector<double>& a) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (size_t i = 0; i < n; ++i) o << a[i] << '\n';
    o << "</DataArray>\n";
  };
  scalar("pressure", f.p);
  scalar("S", f.S);
  scalar("viscosity", f.mu);
  scalar("density", f.rho);
  scalar("shear_rate", f.gd);
  o << "<DataArray type=\"Int32\" Name=\"id\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << f.id[i] << '\n';
  o << "</DataArray>\n</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

void write_deposit(const std::string& path, const Solver& s, double bin) {
  const FluidArrays& f = s.fluid();
  const double dx = s.config().dx;
  std::map<long, std::array<double, 3>> bins;  // top, base, count
  for (size_t i = 0; i < f.size(); ++i) {
    const long b = static_cast<long>(std::floor(f.x[i] / bin));
    auto it = bins.find(b);
    if (it == bins.end()) bins[b] = {f.y[i], f.y[i], 1.0};
    else {
      it->second[0] = std::max(it->second[0], f.y[i]);
      it->second[1] = std::min(it->second[1], f.y[i]);
      it->second[2] += 1;
    }
  }
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  o << std::setprecision(10) << "x,surface,base,thickness,count\n";
  for (auto& kv : bins) {
    const double top = kv.second[0] + 0.5 * dx, base = kv.second[1] - 0.5 * dx;
    o << (kv.first + 0.5) * bin << ',' << top << ',' << base << ',' << top - base << ','
      << static_cast<long>(kv.second[2]) << '\n';
  }
}

std::string write_metrics(const std::string& path, const Solver& s, const RunSummary& r, double pss) {
  nlohmann::ordered_json m;
  m["steps"] = r.steps;
  m["wall_time_s"] = r.wall_time_s;
  m["particles"] = s.fluid().size();
  m["wall_particles"] = s.walls().size();
  m["removed_particles"] = s.removed();
  m["wall_corrections"] = s.wall_corrections();
  m["density_ratio_min"] = s.density_ratio_min();
  m["density_floor_hits"] = s.density_floor_hits();
  m["threads"] = omp_get_max_threads();
  m["particle_steps_per_s"] = pss;
  m["t_end"] = r.t_end;
  m["front_initial"] = r.front_initial;
  m["front_final"] = r.front_final;
  m["front_mass_fraction"] = s.config().front_mass_fraction;
  m["front_farthest_final"] = s.front_at(0.0);
  m["runout"] = r.runout;
  m["final_ke"] = r.ke_final;
  m["peak_ke"] = r.ke_peak;
  m["sound_speed"] = s.c0();
  m["smoothing_length"] = s.h();
  m["viscous_solver"] = s.config().viscous_solver == ViscousSolver::Implicit ? "implicit" : "explicit";
  m["cg_iterations"] = r.cg_iterations;
  m["stop_reason"] = r.stop_reason;
  // nlohmann holds the document and writes keys, strings and integers; the doubles are written
  // here as "%.10g", the text of the stream writer this replaced: nlohmann's dump would add
  // ".0" to whole numbers and its Grisu2 digits are not always the shortest (753.5941823 came
  // out as 753.5941823000001 for 0.1 % of random values rounded to 10 digits).
  std::string text = "{", left_out;
  for (auto it = m.begin(); it != m.end(); ++it) {
    std::string value;
    if (it.value().is_number_float()) {
      const double d = it.value().get<double>();
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", d);
      if (!std::isfinite(d)) {  // JSON has no such number
        left_out += (left_out.empty() ? "" : ", ") + it.key() + " = " + buf;
        continue;
      }
      value = buf;
    } else {
      value = it.value().dump();
    }
    text += (text.size() > 1 ? ",\n  " : "\n  ") + nlohmann::json(it.key()).dump() + ": " + value;
  }
  text += "\n}\n";
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  o << text;
  return left_out;
}

}  // namespace slidechain::sph
