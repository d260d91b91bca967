#include "controller/valve_inversion.hpp"

namespace pta::controller {

ValveCommand invert_valve(const model::Plant& model, const model::PlantState& x, double u) {
  ValveCommand out;
  const model::Plant::FlowLimits limits = model.valve_flow_limits(x);
  out.u_max = limits.inflow;
  out.u_min = limits.outflow;
  if (u >= out.u_max && u > 0.0) {
    out.v = 1.0;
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
  // Inside the limits the flow is C(v) times the flow at unit conductance through the port that u's sign selects.
  const double port =
      u > 0.0 ? out.u_max / model.valve().conductance.max() : out.u_min / model.valve().conductance.min();
  out.v = model.valve().conductance.inverse(u / port);
  return out;
}

} // namespace pta::controller
