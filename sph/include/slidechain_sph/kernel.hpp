// Wendland C2 smoothing kernel in 2D (Wendland 1995; Dehnen & Aly 2012, MNRAS 425, 1068).
// A value type: it holds only the smoothing length; W and its gradient are pure functions.
//   W(r, h) = 7 / (4 pi h^2) (1 - q/2)^4 (1 + 2 q),  q = r / h in [0, 2], zero beyond.
#pragma once
#include <cmath>

namespace slidechain::sph {

struct WendlandC2 {
  double h;       // smoothing length (m); support radius is 2 h
  double inv_h;   // 1 / h
  double a;       // normalisation 7 / (4 pi h^2)
  double cF;      // -5 a / h^2

  explicit WendlandC2(double h_)
      : h(h_), inv_h(1.0 / h_), a(7.0 / (4.0 * M_PI * h_ * h_)), cF(-5.0 * a / (h_ * h_)) {}

  double support() const { return 2.0 * h; }
  double alpha() const { return a; }

  double W(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double b = 1.0 - 0.5 * q;
    const double a2 = b * b;
    return a * a2 * a2 * (1.0 + 2.0 * q);
  }

  // dW/dr (<= 0)
  double dWdr(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double b = 1.0 - 0.5 * q;
    return -5.0 * a * q * b * b * b * inv_h;
  }

  // F(r) = (dW/dr) / r, so that grad_i W_ij = F * (r_i - r_j). Finite at r -> 0.
  double F(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double b = 1.0 - 0.5 * q;
    return cF * b * b * b;
  }

  // Gradient with respect to r_i of W(|r_i - r_j|); (dx, dy) = r_i - r_j.
  void gradW(double dx, double dy, double& gx, double& gy) const {
    const double f = F(std::sqrt(dx * dx + dy * dy));
    gx = f * dx;
    gy = f * dy;
  }
};

}  // namespace slidechain::sph
