#pragma once
// Integrators see only "state, derivative": the plant does not know how it is integrated.

#include "model/fma_clones.hpp"
#include "model/plant.hpp"

namespace pta::model {

/// One classical Runge-Kutta step of size h (s) of dx/dt = rate(x), for any state with + and scalar *.
template <class State, class Rate>
State rk4_step(const State& x, double h, const Rate& rate) {
  const State k1 = rate(x);
  const State k2 = rate(x + (0.5 * h) * k1);
  const State k3 = rate(x + (0.5 * h) * k2);
  const State k4 = rate(x + h * k3);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// `substeps` RK4 steps of h (s), compiled with fused multiply-add where the CPU has it and with the rate inlined:
/// with a compiled map sampler (Plant::visit_maps) a whole step stays in registers.
template <class State, class Rate>
PTA_FMA_CLONES __attribute__((flatten)) State rk4_steps(State x, double h, int substeps, const Rate& rate) {
  for (int k = 0; k < substeps; ++k) x = rk4_step(x, h, rate);
  return x;
}

/// Fixed-step RK4 with sub-steps: for real time, where every period must cost the same.
struct Rk4 {
  int substeps = 1;
  /// x after dt (s) with the valve held at v over the period (zero-order hold, as the valve driver does).
  [[nodiscard]] PlantState advance(const Plant& plant, const PlantState& x, double valve, double dt) const;
};

/// Adaptive Dormand-Prince 5(4) from Boost.Odeint: the accuracy reference.
struct DormandPrince {
  double absolute_tolerance = 1e-10;
  double relative_tolerance = 1e-10;
  [[nodiscard]] PlantState advance(const Plant& plant, const PlantState& x, double valve, double dt) const;
};

} // namespace pta::model
