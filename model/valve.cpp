#include "model/valve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pta::model {

double FlowFunction::subsonic(double r) const {
  const double x = (r - critical_ratio) / (1.0 - critical_ratio);
  const double base = 1.0 - x * x;
  return subsonic_index == 0.5 ? std::sqrt(base) : std::pow(base, subsonic_index);
}

double FlowFunction::operator()(double r) const {
  if (r <= critical_ratio) return 1.0;
  if (r >= 1.0) return 0.0;
  if (r > laminar_ratio) return subsonic(laminar_ratio) * (1.0 - r) / (1.0 - laminar_ratio);
  return subsonic(r);
}

ConductanceTable::ConductanceTable(std::vector<double> position, std::vector<double> conductance)
    : position_(std::move(position)), conductance_(std::move(conductance)) {
  if (position_.size() != conductance_.size())
    throw std::invalid_argument("position and conductance must have the same number of points");
  if (position_.size() < 2) throw std::invalid_argument("needs at least two points");
  if (position_.front() != -1.0 || position_.back() != 1.0)
    throw std::invalid_argument("positions must run from -1 to 1");
  for (size_t k = 0; k < position_.size(); ++k) {
    if (!std::isfinite(position_[k]) || !std::isfinite(conductance_[k]))
      throw std::invalid_argument("point " + std::to_string(k) + " is not finite");
    if (k > 0 && !(position_[k] > position_[k - 1]))
      throw std::invalid_argument("positions must be strictly increasing (point " + std::to_string(k) + ")");
    if (k > 0 && conductance_[k] < conductance_[k - 1])
      throw std::invalid_argument("conductance must be non-decreasing in position (point " + std::to_string(k) + ")");
    if (position_[k] * conductance_[k] < 0.0)
      throw std::invalid_argument("conductance must be negative for deflation (v < 0) and positive for "
                                  "inflation (v > 0) (point " +
                                  std::to_string(k) + ")");
  }
  if (!(conductance_.back() > 0.0 && conductance_.front() < 0.0))
    throw std::invalid_argument("C(1) must be positive and C(-1) negative");
}

double ConductanceTable::operator()(double v) const {
  if (v >= 1.0) return conductance_.back(); // fully open: exactly C(1), without a search
  if (v <= -1.0) return conductance_.front();
  size_t k = 1;
  while (k + 1 < position_.size() && position_[k] < v) ++k;
  const double t = (v - position_[k - 1]) / (position_[k] - position_[k - 1]);
  return conductance_[k - 1] + t * (conductance_[k] - conductance_[k - 1]);
}

double ConductanceTable::inverse(double c) const {
  if (c == 0.0) return 0.0;
  if (c >= conductance_.back()) return 1.0;
  if (c <= conductance_.front()) return -1.0;
  // Segment with C_{k-1} < c <= C_k for inflow, C_{k-1} <= c < C_k for outflow: the dead-band edge wins.
  size_t k = 1;
  if (c > 0.0) {
    while (conductance_[k] < c) ++k;
  } else {
    while (conductance_[k] <= c) ++k;
  }
  const double t = (c - conductance_[k - 1]) / (conductance_[k] - conductance_[k - 1]);
  return position_[k - 1] + t * (position_[k] - position_[k - 1]);
}

double Valve::mass_flow(double v, double chamber_pressure, double ambient_pressure, double ambient_density) const {
  return mass_flow_at_conductance(conductance(v), chamber_pressure, ambient_pressure, ambient_density);
}

} // namespace pta::model
