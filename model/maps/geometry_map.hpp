#pragma once
// Maps of a rectangular chamber from its geometry: both layers bulge into circular arcs (pouch-motor model,
// Niiyama et al. 2015) with the fabric's strain correction; n equal chambers in series. docs/background.md section 3.

#include "model/maps/maps.hpp"

namespace pta::model {

struct ChamberGeometry {
  double width = 0.2;        ///< w in m, across the pull
  double length = 0.2;       ///< L0 in m, free length along the pull
  int chambers = 1;          ///< chambers in series: travel times n, force unchanged, volume times n
  double strain = 0.0;       ///< Ce in 1/Pa: fabric compliance; 0 for an inextensible chamber
  double dead_volume = 0.0;  ///< m^3 of tube and fittings, added once
  double max_pressure = 1e5; ///< Pa relative: the top of the range the map is declared valid on
};

/// F = p_rel w L0 cos(theta)/theta, V = n w L0^2 (theta - sin cos)/(2 theta^2) + V_dead, where the arc half-angle
/// theta solves (1 - sin(theta)/theta)(1 + pi/(pi-2) Ce p_rel) - Ce p_rel = z/(n L0).
/// Beyond the travel limit (theta = pi/2) the chamber is slack: no force, full volume.
class GeometryMap final : public ChamberMaps {
public:
  explicit GeometryMap(const ChamberGeometry& geometry);
  [[nodiscard]] ChamberSample evaluate(double z, double p_rel) const override;
  /// z from the flattest arc the solver resolves to the travel limit; p_rel from 0 to max_pressure.
  [[nodiscard]] MapRange range() const override;
  /// Travel limit in m, where theta reaches pi/2: n L0 (1 - 2/pi) whatever the pressure, since the strain
  /// correction vanishes there.
  [[nodiscard]] double travel_limit() const;
  [[nodiscard]] const ChamberGeometry& geometry() const { return geometry_; }

  /// Flattest arc the map resolves (rad); flatter points are out of range and evaluated there.
  static constexpr double min_half_angle = 1e-3;

private:
  ChamberGeometry geometry_;
};

} // namespace pta::model
