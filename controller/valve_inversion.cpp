#include "controller/valve_inversion.hpp"

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

#include <utility>

namespace pta::controller {

namespace {

/// kg/s per unit conductance from the supply into the chamber at state x with the valve commanded to v.
double supply_port_flow(const model::Plant& model, const model::PlantState& x, const SupplyDroop& droop, double v) {
  const model::Gas& gas = model.gas();
  const model::Valve& valve = model.valve();
  return model::valve_mass_flow(valve.flow_function, 1.0, droop.supply(valve.supply_pressure, v),
                                x.p_rel + gas.ambient_pressure, gas.ambient_pressure, gas.ambient_density);
}

/// kg/s into the chamber at command v with the drooping supply.
double drooped_inflow(const model::Plant& model, const model::PlantState& x, const SupplyDroop& droop, double v) {
  return model.valve().conductance(v) * supply_port_flow(model, x, droop, v);
}

/// The command at which the drooping supply's inflow peaks, and that inflow (kg/s): the supply may fall faster than
/// the spool opens, so the peak can lie below v = 1. A scan of 20 steps, then Brent's search in the best one's
/// neighbourhood.
std::pair<double, double> peak_inflow(const model::Plant& model, const model::PlantState& x, const SupplyDroop& droop) {
  constexpr int steps = 20;
  int best = steps;
  double best_flow = drooped_inflow(model, x, droop, 1.0);
  for (int k = steps - 1; k > 0; --k)
    if (const double flow = drooped_inflow(model, x, droop, static_cast<double>(k) / steps); flow > best_flow) {
      best = k;
      best_flow = flow;
    }
  if (best == steps) return {1.0, best_flow};
  const auto [v, negative] = boost::math::tools::brent_find_minima(
      [&](double v) { return -drooped_inflow(model, x, droop, v); }, static_cast<double>(best - 1) / steps,
      static_cast<double>(best + 1) / steps, 40);
  return {v, -negative};
}

} // namespace

double inflow_limit(const model::Plant& model, const model::PlantState& x, const SupplyDroop& droop) {
  if (droop.droop == 0.0) return model.valve_flow_limits(x).inflow;
  return peak_inflow(model, x, droop).second;
}

ValveCommand invert_valve(const model::Plant& model, const model::PlantState& x, double u, const SupplyDroop& droop) {
  ValveCommand out;
  const model::Plant::FlowLimits limits = model.valve_flow_limits(x);
  const auto [peak_v, peak_flow] = droop.droop == 0.0 ? std::pair{1.0, limits.inflow} : peak_inflow(model, x, droop);
  out.u_max = peak_flow;
  out.u_min = limits.outflow;
  if (u >= out.u_max && u > 0.0) {
    out.v = peak_v;
    out.saturated = u > out.u_max;
    out.cut = u - out.u_max;
    return out;
  }
  if (u <= out.u_min && u < 0.0) {
    out.v = -1.0;
    out.saturated = u < out.u_min;
    out.cut = u - out.u_min;
    return out;
  }
  if (u == 0.0) return out;
  if (u > 0.0 && droop.droop > 0.0) {
    // The inflow rises with v up to its peak: the one command below it that gives u.
    boost::uintmax_t iterations = 60;
    const auto [low, high] =
        boost::math::tools::toms748_solve([&](double v) { return drooped_inflow(model, x, droop, v) - u; }, 0.0, peak_v,
                                          boost::math::tools::eps_tolerance<double>(40), iterations);
    out.v = 0.5 * (low + high);
    return out;
  }
  // Inside the limits the flow is C(v) times the flow at unit conductance through the port that u's sign selects.
  const double port =
      u > 0.0 ? out.u_max / model.valve().conductance.max() : out.u_min / model.valve().conductance.min();
  out.v = model.valve().conductance.inverse(u / port);
  return out;
}

} // namespace pta::controller
