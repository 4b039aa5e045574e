// Wendland quintic (C2) kernel.
//
//   W(q) = alpha_D (1 - q/2)^4 (2q + 1),  q = r/h,  support 2h,
//   alpha_D = 7/(4 pi h^2) in 2D,  21/(16 pi h^3) in 3D.
// Wendland (1995), Adv. Comput. Math. 4, 389-396. The 3D constant follows from
// 4 pi h^3 * int_0^2 q^2 (1-q/2)^4 (2q+1) dq = 16 pi h^3 / 21 (tested).
//
// Kernel concept used by the pair loop (every kernel type provides it):
//   static constexpr Real support_q;      support radius in units of h
//   Real support() const;                 support radius in m
//   Real W(Real r) const;                 kernel value, 1/m^Dim
//   Real dW_dr(Real r) const;             radial derivative, 1/m^(Dim+1)
//   Real grad_factor(Real r) const;       F with grad_a W_ab = F * (x_a - x_b)
#pragma once

#include "damsph/core/types.hpp"

namespace damsph {

template <int Dim>
class Wendland {
 public:
  static constexpr const char* name = "wendland";
  static constexpr Real support_q = 2;

  static constexpr Real normalisation_q() {
    return Dim == 2 ? 7.0 / (4.0 * pi) : 21.0 / (16.0 * pi);
  }

  explicit Wendland(Real h)
      : h_(h), inv_h_(1 / h), alpha_(normalisation_q() / (Dim == 2 ? h * h : h * h * h)) {}

  Real h() const { return h_; }
  Real support() const { return support_q * h_; }

  Real W(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2) return 0;
    const Real t = 1 - 0.5 * q;
    const Real t2 = t * t;
    return alpha_ * t2 * t2 * (2 * q + 1);
  }

  // dW/dq = -5 alpha q (1 - q/2)^3, so grad W = -5 alpha/h^2 (1-q/2)^3 (x_a - x_b):
  // no division by r, and finite at r = 0.
  Real grad_factor(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2) return 0;
    const Real t = 1 - 0.5 * q;
    return -5 * alpha_ * inv_h_ * inv_h_ * t * t * t;
  }

  Real dW_dr(Real r) const { return grad_factor(r) * r; }

 private:
  Real h_, inv_h_, alpha_;
};

}  // namespace damsph
