#include "harness/qualify/qualify.hpp"

#include "controller/feasibility.hpp"

#include <cmath>
#include <memory>

namespace pta::harness {

model::Plant plant_with_geometry(const model::Plant& base, const model::ChamberGeometry& geometry) {
  return model::Plant(std::make_shared<model::GeometryMap>(geometry), base.load(), base.gas(), base.valve());
}

double static_travel(const model::Plant& plant, double p_rel) {
  const model::MapRange range = plant.maps().range();
  const double z = plant.rest_state(p_rel).z;
  return z >= range.z_min && z <= range.z_max ? z : NAN;
}

Qualification qualify(const std::string& name, const model::Plant& base, const model::ChamberGeometry& geometry,
                      const QualifyRequest& request) {
  const model::Plant plant = plant_with_geometry(base, geometry);
  const auto& maps = static_cast<const model::GeometryMap&>(plant.maps());
  const model::MapRange range = maps.range();
  Qualification q;
  q.name = name;
  q.geometry = geometry;
  q.travel_limit = maps.travel_limit();
  q.peak_force = maps.evaluate(range.z_min, range.p_max).force.value;
  for (int k = 0; k < request.envelope_points; ++k) {
    const double z = range.z_min + (range.z_max - range.z_min) * k / (request.envelope_points - 1);
    q.envelope.push_back({z, maps.evaluate(z, range.p_max).force.value});
  }
  for (const double p : request.pressures) q.static_travel.push_back(static_travel(plant, p));
  const auto shortest = [&](double from, double to) {
    const controller::Feasibility f = controller::assess_move(plant, from, to, 1.0, request.feasibility_threshold);
    return f.shortest_duration;
  };
  q.shortest_inflation = shortest(request.move_from, request.move_to);
  q.shortest_deflation = shortest(request.move_to, request.move_from);
  return q;
}

} // namespace pta::harness
