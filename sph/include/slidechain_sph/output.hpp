// Writers of slidechain-sph output: VTU particle frames (ASCII XML, vertex cells), series.csv,
// deposit.csv, metrics.json.
#pragma once
#include <string>

#include "slidechain_sph/solver.hpp"

namespace slidechain::sph {

void write_vtu(const std::string& path, const Solver& s);
// Free-surface height against x in bins of width `bin`: x, surface, base, thickness, count.
void write_deposit(const std::string& path, const Solver& s, double bin);
// metrics.json (numbers with 10 significant digits). A value that is not finite has no JSON
// form and is left out: returns those keys as "key = value, ..." (empty when there are none).
[[nodiscard]] std::string write_metrics(const std::string& path, const Solver& s, const RunSummary& r,
                                        double particle_steps_per_s);

}  // namespace slidechain::sph
