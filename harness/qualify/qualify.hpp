#pragma once
// Qualifying new chamber geometries without a measurement campaign (the paper's future work): on the reference rig's
// load, gas and valve, the maps of each geometry (model/maps/geometry_map) give its force-travel envelope, its static
// travel per pressure, and the fastest feasible transition time of a given move in each direction.

#include "model/maps/geometry_map.hpp"
#include "model/plant.hpp"

#include <string>
#include <vector>

namespace pta::harness {

struct QualifyRequest {
  std::vector<double> pressures;      ///< Pa relative: the static travel at each
  double move_from = 0.018;           ///< m: the move whose fastest feasible T is sought, inflation from -> to
  double move_to = 0.026;             ///< m
  double feasibility_threshold = 0.8; ///< of the valve's flow (the paper's rule)
  int envelope_points = 41;           ///< travel samples of the force-travel envelope
};

struct EnvelopePoint {
  double z = 0.0;     ///< m
  double force = 0.0; ///< N at the geometry's top pressure: the most the chamber pulls at this travel
};

struct Qualification {
  std::string name;
  model::ChamberGeometry geometry;
  double travel_limit = 0.0; ///< m, where the chamber goes slack
  double peak_force = 0.0;   ///< N, at the flattest resolved travel and the top pressure
  std::vector<EnvelopePoint> envelope;
  std::vector<double> static_travel; ///< m per request pressure; NaN where the load line and the map do not meet
  double shortest_inflation = 0.0;   ///< s, NaN when no T up to 60 s fits (or the move leaves the maps)
  double shortest_deflation = 0.0;   ///< s
};

/// The rig of `base` with the chamber replaced by `geometry`.
[[nodiscard]] model::Plant plant_with_geometry(const model::Plant& base, const model::ChamberGeometry& geometry);

[[nodiscard]] Qualification qualify(const std::string& name, const model::Plant& base,
                                    const model::ChamberGeometry& geometry, const QualifyRequest& request);

/// z where the chamber's force at p_rel holds the load at rest, F(z, p_rel) = k1 z - m1 g; NaN when it does not
/// within the maps' range.
[[nodiscard]] double static_travel(const model::Plant& plant, double p_rel);

} // namespace pta::harness
