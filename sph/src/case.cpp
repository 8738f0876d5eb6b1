#include "slidechain_sph/case.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace slidechain::sph {
namespace {

using Json = nlohmann::json;

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Reads the keys of one JSON object with type and range checks; unknown keys are errors.
class Reader {
 public:
  Reader(const Json& obj, std::string prefix, std::string source)
      : obj_(obj), prefix_(std::move(prefix)), source_(std::move(source)) {
    if (!obj_.is_object()) fail(prefix_.empty() ? "<top>" : prefix_.substr(0, prefix_.size() - 1), "must be an object");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw CaseError(source_ + ": key '" + key + "' " + what);
  }
  bool has(const std::string& k) {
    used_.insert(k);
    return obj_.contains(k);
  }
  const Json& get(const std::string& k) {
    used_.insert(k);
    return obj_.at(k);
  }
  std::string full(const std::string& k) const { return prefix_ + k; }

  double num(const std::string& k, double def, double lo, double hi, bool required = false,
             bool lo_open = false) {
    if (!has(k)) {
      if (required) fail(full(k), "is missing (required)");
      return def;
    }
    const Json& v = get(k);
    if (!v.is_number()) fail(full(k), "must be a number");
    const double d = v.get<double>();
    if (d < lo || d > hi || (lo_open && d == lo))
      fail(full(k), "= " + fmt(d) + " is out of range (" + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "])");
    return d;
  }
  bool boolean(const std::string& k, bool def) {
    if (!has(k)) return def;
    const Json& v = get(k);
    if (!v.is_boolean()) fail(full(k), "must be true or false");
    return v.get<bool>();
  }
  std::string choice(const std::string& k, const std::string& def, const std::vector<std::string>& allowed) {
    if (!has(k)) return def;
    const Json& v = get(k);
    if (!v.is_string()) fail(full(k), "must be a string");
    const std::string& str = v.get_ref<const std::string&>();
    if (std::find(allowed.begin(), allowed.end(), str) == allowed.end()) {
      std::string list;
      for (auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(full(k), "= '" + str + "' is not one of: " + list);
    }
    return str;
  }
  void finish() const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it)
      if (!used_.count(it.key())) fail(full(it.key()), "is not a known key");
  }

 private:
  const Json& obj_;
  std::string prefix_, source_;
  std::set<std::string> used_;
};

std::string dirname_of(const std::string& p) {
  const size_t s = p.find_last_of('/');
  return s == std::string::npos ? std::string(".") : p.substr(0, s);
}

std::string resolve(const std::string& base, const std::string& p) {
  if (!p.empty() && p[0] == '/') return p;
  return base + "/" + p;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream is(line);
  while (std::getline(is, cur, ',')) {
    cur.erase(0, cur.find_first_not_of(" \t\r"));
    cur.erase(cur.find_last_not_of(" \t\r") + 1);
    out.push_back(cur);
  }
  return out;
}

double parse_double(const std::string& s, const std::string& where) {
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(d)) throw CaseError(where + ": '" + s + "' is not a finite number");
  return d;
}

// A file name of the case: a string without NUL (a \u0000 escape would cut the name short where
// the operating system reads it).
bool is_file_name(const Json& v) {
  return v.is_string() && v.get_ref<const std::string&>().find('\0') == std::string::npos;
}

Polyline polyline_from_json(const Json& v, const std::string& key, const std::string& src) {
  Polyline pl;
  if (!v.is_array()) throw CaseError(src + ": key '" + key + "' must be an array of [x, y] points");
  for (auto& pt : v) {
    if (!pt.is_array() || pt.size() != 2 || !pt[0].is_number() || !pt[1].is_number())
      throw CaseError(src + ": key '" + key + "' must be an array of [x, y] points");
    pl.x.push_back(pt[0].get<double>());
    pl.y.push_back(pt[1].get<double>());
  }
  if (pl.x.size() < 2) throw CaseError(src + ": key '" + key + "' needs at least two points");
  return pl;
}

}  // namespace

Case parse_case(const std::string& text, const std::string& source, const std::string& base_dir) {
  // Strict JSON (RFC 8259): nan, inf, hex numbers and numbers beyond the range of a double are
  // parse errors, so every number below is finite; \u escapes are decoded to UTF-8.
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {
    // what() is "[json.exception.<kind>.<id>] <message>": a syntax error's message starts with
    // "parse error at line L, column C", a number too large for a double is an out_of_range
    std::string w = e.what();
    w = w.substr(w.find("] ") + 2);
    if (w.rfind("parse error", 0) != 0) w = "parse error: " + w;
    throw CaseError(source + ": JSON " + w);
  }
  Case c;
  c.source = source;
  const double inf = std::numeric_limits<double>::infinity();
  Reader r(root, "", source);
  c.dx = r.num("dx", 0, 0, inf, true, true);
  c.h_factor = r.num("h_factor", 1.5, 1.0, 3.0);
  c.end_time = r.num("end_time", 0, 0, inf, true, true);
  c.max_steps = static_cast<long>(r.num("max_steps", 0, 0, 1e12));
  if (r.has("gravity")) {
    const Json& g = r.get("gravity");
    if (!g.is_array() || g.size() != 2 || !g[0].is_number() || !g[1].is_number())
      r.fail("gravity", "must be [gx, gy] in m/s2");
    c.gx = g[0].get<double>();
    c.gy = g[1].get<double>();
  }
  c.sound_speed = r.num("sound_speed", 0, 0, inf);
  c.eos_gamma = r.num("eos_gamma", 7, 1, 7);
  c.delta = r.num("delta", 0.1, 0, 1);
  c.tension_cutoff = r.boolean("tension_cutoff", false);
  c.density_floor = r.num("density_floor", 0.0, 0, 1);
  c.artificial_viscosity = r.num("artificial_viscosity", 0.0, 0, 10);
  c.harmonic_viscosity = r.choice("viscosity_mean", "arithmetic", {"arithmetic", "harmonic"}) == "harmonic";
  c.cfl = r.num("cfl", 0.25, 0, 1, false, true);
  c.force_factor = r.num("force_factor", 0.25, 0, 1, false, true);
  c.viscous_factor = r.num("viscous_factor", 0.125, 0, 1, false, true);
  c.viscous_solver = r.choice("viscous_solver", "implicit", {"implicit", "explicit"}) == "implicit"
                         ? ViscousSolver::Implicit : ViscousSolver::Explicit;
  c.cg_tolerance = r.num("cg_tolerance", 1e-8, 0, 1, false, true);
  c.cg_max_iterations = static_cast<int>(r.num("cg_max_iterations", 500, 1, 1e6));
  c.init_hydrostatic = r.boolean("init_hydrostatic", true);
  c.saturation = r.num("saturation", 0, 0, 1);

  // rheology
  const std::string law = r.choice("rheology", "", {"newtonian", "bingham_biviscous", "saturation_power_law", "mu_i"});
  if (law.empty()) r.fail("rheology", "is missing (required)");
  c.rheology.law = parse_rheology_law(law);
  {
    static const Json empty = Json::object();
    const Json& co = r.has("rheology_coeffs") ? r.get("rheology_coeffs") : empty;
    Reader q(co, "rheology_coeffs.", source);
    RheologyParams& p = c.rheology;
    // the default of an absent key is the one of rheology_laws.hpp, which p holds
    p.mu_max = q.num("mu_max", p.mu_max, 0, inf, false, true);
    p.gamma_dot_min = q.num("gamma_dot_min", p.gamma_dot_min, 0, inf, false, true);
    switch (p.law) {
      case RheologyLaw::Newtonian:
        p.mu = q.num("mu", 0, 0, inf, true);
        break;
      case RheologyLaw::BinghamBiviscous:
        p.mu_B = q.num("mu_B", 0, 0, inf, true, true);
        p.tau_y = q.num("tau_y", 0, 0, inf, true);
        p.M = q.num("M", p.M, 1, inf);
        break;
      case RheologyLaw::SaturationPowerLaw:
        p.d_p = q.num("d_p", 0, 0, inf, true, true);
        p.rho_p = q.num("rho_p", p.rho_p, 0, inf, false, true);
        p.p_min = q.num("p_min", p.p_min, 0, inf, false, true);
        break;
      case RheologyLaw::MuI:
        p.d_p = q.num("d_p", 0, 0, inf, true, true);
        p.rho_p = q.num("rho_p", p.rho_p, 0, inf, false, true);
        p.p_min = q.num("p_min", p.p_min, 0, inf, false, true);
        p.mu_s = q.num("mu_s", p.mu_s, 0, inf);
        p.mu_2 = q.num("mu_2", p.mu_2, 0, inf);
        p.I0 = q.num("I0", p.I0, 0, inf, false, true);
        if (p.mu_2 < p.mu_s) q.fail("rheology_coeffs.mu_2", "must be >= mu_s");
        break;
    }
    q.finish();
  }

  // density
  if (r.has("density")) {
    Reader d(r.get("density"), "density.", source);
    c.density_eq16 = d.choice("model", "constant", {"constant", "bulk_eq16"}) == "bulk_eq16";
    c.rho0 = d.num("rho0", 1000, 0, inf, false, true);
    c.rho_p = d.num("rho_p", 2650, 0, inf, false, true);
    c.rho_water = d.num("rho_water", 1000, 0, inf, false, true);
    c.porosity = d.num("porosity", 0.4, 0, 1);
    d.finish();
  }

  // walls
  if (r.has("walls")) {
    Reader w(r.get("walls"), "walls.", source);
    const std::string bc = w.choice("boundary", "no_slip", {"no_slip", "free_slip", "navier_slip"});
    c.wall_bc = bc == "no_slip" ? WallBC::NoSlip : bc == "free_slip" ? WallBC::FreeSlip : WallBC::NavierSlip;
    c.slip_length = w.num("slip_length", 0, 0, inf);
    c.wall_layers = static_cast<int>(w.num("layers", 0, 0, 20));
    c.wall_clearance = w.num("clearance", 0.25, 0, 0.5);
    c.wall_friction = w.num("friction", 0.0, 0, 2);
    if (w.has("terrain")) {
      const Json& t = w.get("terrain");
      std::vector<std::string> files;
      if (is_file_name(t)) files.push_back(t.get<std::string>());
      else if (t.is_array()) {
        for (auto& e : t) {
          if (!is_file_name(e)) w.fail("walls.terrain", "must be a file name or a list of file names");
          files.push_back(e.get<std::string>());
        }
      } else w.fail("walls.terrain", "must be a file name or a list of file names");
      for (auto& f : files) c.polylines.push_back(read_polyline(resolve(base_dir, f)));
    }
    if (w.has("polylines")) {
      const Json& pls = w.get("polylines");
      if (!pls.is_array()) w.fail("walls.polylines", "must be a list of polylines");
      for (auto& pl : pls) c.polylines.push_back(polyline_from_json(pl, "walls.polylines", source));
    }
    w.finish();
  }
  if (c.wall_bc == WallBC::NavierSlip && !(c.slip_length > 0))
    r.fail("walls.slip_length", "must be > 0 for boundary 'navier_slip'");

  if (r.has("periodic_x")) {
    const Json& p = r.get("periodic_x");
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() ||
        !(p[1].get<double>() > p[0].get<double>()))
      r.fail("periodic_x", "must be [x0, x1] with x1 > x0");
    c.periodic_x = true;
    c.periodic_x0 = p[0].get<double>();
    c.periodic_x1 = p[1].get<double>();
  }
  if (r.has("domain")) {
    const Json& d = r.get("domain");
    if (!d.is_array() || d.size() != 4) r.fail("domain", "must be [xmin, xmax, ymin, ymax]");
    for (int k = 0; k < 4; ++k) {
      if (!d[k].is_number()) r.fail("domain", "must be [xmin, xmax, ymin, ymax]");
      c.domain[k] = d[k].get<double>();
    }
    if (!(c.domain[1] > c.domain[0] && c.domain[3] > c.domain[2])) r.fail("domain", "must have xmax > xmin and ymax > ymin");
    c.has_domain = true;
  }

  // output
  if (r.has("output")) {
    Reader o(r.get("output"), "output.", source);
    c.frame_interval = o.num("frame_interval", 0, 0, inf);
    if (o.has("frame_times")) {
      const Json& ft = o.get("frame_times");
      if (!ft.is_array()) o.fail("output.frame_times", "must be a list of times (s)");
      for (auto& e : ft) {
        if (!e.is_number() || e.get<double>() < 0) o.fail("output.frame_times", "must hold non-negative numbers (s)");
        if (!c.frame_times.empty() && e.get<double>() <= c.frame_times.back())
          o.fail("output.frame_times", "must be increasing");
        c.frame_times.push_back(e.get<double>());
      }
    }
    c.series_interval = o.num("series_interval", 0, 0, inf);
    c.deposit_bin = o.num("deposit_bin", 0, 0, inf);
    c.front_positive_x = o.choice("front_direction", "+x", {"+x", "-x"}) == "+x";
    c.front_mass_fraction = o.num("front_mass_fraction", 0, 0, 0.5);
    o.finish();
  }
  if (r.has("stop")) {
    Reader s(r.get("stop"), "stop.", source);
    c.stop_ke_fraction = s.num("ke_fraction", 0, 0, 1);
    c.stop_hold_time = s.num("hold_time", 0.5, 0, inf);
    if (s.has("front_limit")) {
      c.has_front_limit = true;
      c.front_limit = s.num("front_limit", 0, -inf, inf);
    }
    c.stop_min_time = s.num("min_time", 0, 0, inf);
    s.finish();
  }

  if (r.has("particles")) {
    const Json& p = r.get("particles");
    if (!is_file_name(p)) r.fail("particles", "must be a file name");
    c.particles_file = resolve(base_dir, p.get<std::string>());
  }
  r.finish();
  return c;
}

Case load_case(const std::string& path, bool need_particles) {
  std::ifstream f(path);
  if (!f) throw CaseError(path + ": cannot open case file");
  std::stringstream ss;
  ss << f.rdbuf();
  Case c = parse_case(ss.str(), path, dirname_of(path));
  if (need_particles && c.particles_file.empty()) throw CaseError(path + ": key 'particles' is missing (required)");
  return c;
}

Polyline read_polyline(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw CaseError(path + ": cannot open terrain file");
  std::string line;
  if (!std::getline(f, line)) throw CaseError(path + ": empty terrain file");
  auto head = split_csv_line(line);
  int ix = -1, iy = -1;
  for (size_t k = 0; k < head.size(); ++k) {
    if (head[k] == "x") ix = static_cast<int>(k);
    if (head[k] == "y") iy = static_cast<int>(k);
  }
  if (ix < 0 || iy < 0) throw CaseError(path + ": header must name columns 'x' and 'y'");
  Polyline pl;
  int ln = 1;
  while (std::getline(f, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto cols = split_csv_line(line);
    const std::string where = path + ":" + std::to_string(ln);
    if (static_cast<int>(cols.size()) <= std::max(ix, iy)) throw CaseError(where + ": too few columns");
    pl.x.push_back(parse_double(cols[ix], where));
    pl.y.push_back(parse_double(cols[iy], where));
  }
  if (pl.x.size() < 2) throw CaseError(path + ": a terrain polyline needs at least two points");
  return pl;
}

InputParticles read_particles(const std::string& path, const Case& c) {
  std::ifstream f(path);
  if (!f) throw CaseError(path + ": cannot open particle file");
  std::string line;
  if (!std::getline(f, line)) throw CaseError(path + ": empty particle file");
  auto head = split_csv_line(line);
  std::map<std::string, int> col;
  for (size_t k = 0; k < head.size(); ++k) col[head[k]] = static_cast<int>(k);
  static const std::set<std::string> known = {"x", "y", "kind", "S", "u", "v", "p", "nx", "ny", "wall_dist"};
  for (auto& h : head)
    if (!known.count(h)) throw CaseError(path + ": unknown column '" + h + "' (known: x, y, kind, S, u, v, p, nx, ny, wall_dist)");
  if (!col.count("x") || !col.count("y")) throw CaseError(path + ": header must name columns 'x' and 'y'");
  InputParticles in;
  in.has_p = col.count("p") > 0;
  in.walls_have_normals = col.count("nx") && col.count("ny") && col.count("wall_dist");
  auto get = [&](const std::vector<std::string>& cols, const char* name, double def, const std::string& where) {
    auto it = col.find(name);
    if (it == col.end()) return def;
    if (it->second >= static_cast<int>(cols.size())) throw CaseError(where + ": too few columns");
    return parse_double(cols[it->second], where);
  };
  int ln = 1;
  while (std::getline(f, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto cols = split_csv_line(line);
    const std::string where = path + ":" + std::to_string(ln);
    std::string kind = "fluid";
    if (col.count("kind")) {
      if (col["kind"] >= static_cast<int>(cols.size())) throw CaseError(where + ": too few columns");
      kind = cols[col["kind"]];
    }
    const double x = get(cols, "x", 0, where), y = get(cols, "y", 0, where);
    if (kind == "fluid") {
      in.x.push_back(x);
      in.y.push_back(y);
      in.u.push_back(get(cols, "u", 0, where));
      in.v.push_back(get(cols, "v", 0, where));
      const double S = get(cols, "S", c.saturation, where);
      if (S < 0 || S > 1) throw CaseError(where + ": column 'S' = " + fmt(S) + " is out of range [0, 1]");
      in.S.push_back(S);
      in.p.push_back(get(cols, "p", 0, where));
    } else if (kind == "wall") {
      in.wx.push_back(x);
      in.wy.push_back(y);
      in.wnx.push_back(get(cols, "nx", 0, where));
      in.wny.push_back(get(cols, "ny", 0, where));
      const double d = get(cols, "wall_dist", 0, where);
      if (d < 0) throw CaseError(where + ": column 'wall_dist' = " + fmt(d) + " must be >= 0");
      in.wdist.push_back(d);
    } else {
      throw CaseError(where + ": column 'kind' = '" + kind + "' is not one of: fluid, wall");
    }
  }
  if (in.x.empty()) throw CaseError(path + ": no fluid particles");
  if (!in.wx.empty() && c.wall_bc == WallBC::NavierSlip && !in.walls_have_normals)
    throw CaseError(path + ": wall particles need columns nx, ny, wall_dist for boundary 'navier_slip'");
  return in;
}

void generate_wall_particles(const std::vector<Polyline>& lines, double dx, int layers, bool periodic,
                             double px0, double px1, std::vector<double>& x, std::vector<double>& y,
                             std::vector<double>& nx, std::vector<double>& ny, std::vector<double>& dist) {
  if (lines.empty()) return;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (auto& l : lines)
    for (size_t k = 0; k < l.x.size(); ++k) {
      xmin = std::min(xmin, l.x[k]); xmax = std::max(xmax, l.x[k]);
      ymin = std::min(ymin, l.y[k]); ymax = std::max(ymax, l.y[k]);
    }
  const double pad = (layers + 1) * dx;
  xmin -= pad; xmax += pad; ymin -= pad; ymax += pad;
  if (periodic) { xmin = px0; xmax = px1; }
  const long i0 = static_cast<long>(std::floor(xmin / dx)), i1 = static_cast<long>(std::ceil(xmax / dx));
  const long j0 = static_cast<long>(std::floor(ymin / dx)), j1 = static_cast<long>(std::ceil(ymax / dx));
  const double thick = layers * dx;
  for (long j = j0; j <= j1; ++j) {
    for (long i = i0; i <= i1; ++i) {
      const double px = (i + 0.5) * dx, py = (j + 0.5) * dx;
      if (periodic && (px < px0 || px >= px1)) continue;
      // nearest point over all polylines; signed by the side of the nearest feature
      double best = 1e300, bnx = 0, bny = 0, bsign = 1;
      for (auto& l : lines) {
        const size_t ns = l.x.size() - 1;
        for (size_t s = 0; s < ns; ++s) {
          const double ax = l.x[s], ay = l.y[s], bx = l.x[s + 1], by = l.y[s + 1];
          const double tx = bx - ax, ty = by - ay, len2 = tx * tx + ty * ty;
          if (len2 <= 0) continue;
          double t = ((px - ax) * tx + (py - ay) * ty) / len2;
          t = std::min(1.0, std::max(0.0, t));
          const double cxp = ax + t * tx, cyp = ay + t * ty;
          const double ddx = px - cxp, ddy = py - cyp, d2 = ddx * ddx + ddy * ddy;
          if (d2 < best - 1e-14 * dx * dx) {
            best = d2;
            // left normal of the segment points into the fluid
            const double len = std::sqrt(len2);
            double snx = -ty / len, sny = tx / len;
            // at a shared vertex use the mean of the two adjacent normals (pseudo-normal)
            if ((t <= 0.0 && s > 0) || (t >= 1.0 && s + 1 < ns)) {
              const size_t o = t <= 0.0 ? s - 1 : s + 1;
              const double ox = l.x[o + 1] - l.x[o], oy = l.y[o + 1] - l.y[o], ol = std::hypot(ox, oy);
              if (ol > 0) { snx += -oy / ol; sny += ox / ol; }
            }
            bsign = (ddx * snx + ddy * sny) >= 0 ? 1.0 : -1.0;
            const double dl = std::sqrt(d2);
            if (dl > 1e-12) { bnx = -ddx / dl * bsign * -1.0; bny = -ddy / dl * bsign * -1.0; }
            else { const double nl = std::hypot(snx, sny); bnx = snx / nl; bny = sny / nl; }
          }
        }
      }
      const double d = std::sqrt(best);
      if (bsign < 0 && d < thick) {
        x.push_back(px);
        y.push_back(py);
        // normal: from the wall particle towards the nearest wall point (into the fluid)
        const double l = std::hypot(bnx, bny);
        nx.push_back(l > 0 ? bnx / l : 0.0);
        ny.push_back(l > 0 ? bny / l : 1.0);
        dist.push_back(d);
      }
    }
  }
}

}  // namespace slidechain::sph
