#pragma once
// Force and volume maps of a PTA chamber: F(z, p_rel) and V(z, p_rel) with analytic partials.

namespace pta::model {

/// One map value with its partials at a point (z, p_rel).
struct MapSample {
  double value = 0.0;   ///< N for a force map, m^3 for a volume map
  double d_dz = 0.0;    ///< partial in travel z: N/m or m^3/m
  double d_dp = 0.0;    ///< partial in relative pressure: N/Pa or m^3/Pa
  bool in_range = true; ///< false where the point lies outside the data the map is valid on
};

/// Force and volume at one point: what the plant and the controller need from a chamber.
struct ChamberSample {
  MapSample force;  ///< tensile force in N, never negative
  MapSample volume; ///< chamber volume in m^3, dead volume included
};

/// Rectangle of (z, p_rel) a map is valid on; z in m, p_rel in Pa.
struct MapRange {
  double z_min = 0.0, z_max = 0.0;
  double p_min = 0.0, p_max = 0.0;
  [[nodiscard]] bool contains(double z, double p_rel) const {
    return z >= z_min && z <= z_max && p_rel >= p_min && p_rel <= p_max;
  }
};

/// The one interface behind which polynomial (eq 1) and geometry-derived maps stand.
class ChamberMaps {
public:
  virtual ~ChamberMaps() = default;
  /// Force and volume at travel z (m, contraction from the flat length) and p_rel = p - p_a (Pa).
  [[nodiscard]] virtual ChamberSample evaluate(double z, double p_rel) const = 0;
  /// Where the maps are valid (for polynomial maps: where they were fitted).
  [[nodiscard]] virtual MapRange range() const = 0;
};

} // namespace pta::model
