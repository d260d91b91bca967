#include "harness/qualify/qualify_file.hpp"
#include "common/file_output.hpp"
#include "common/text_digits.hpp"
#include "harness/report/escape.hpp"
#include "harness/report/html_page.hpp"
#include "harness/report/plot.hpp"
#include "model/file/plant_file.hpp"
#include "model/file/strict_yaml.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;

/// The force-travel envelope at the top pressure with the load line, and the static travel over pressure.
std::string qualification_plots(const QualifyFile& file, const model::Plant& base,
                                const std::vector<Qualification>& results) {
  plot::Panel envelope{.x_label = "travel z [mm]", .y_label = "force at the top pressure [kN]", .series = {}};
  plot::Panel travel{.x_label = "pressure p_rel [kPa]", .y_label = "static travel [mm]", .series = {}};
  double z_low = INFINITY, z_high = -INFINITY;
  for (const Qualification& q : results) {
    plot::Series& force = envelope.series.emplace_back();
    force.title = q.name;
    force.width = 2.0;
    for (const EnvelopePoint& point : q.envelope) {
      force.x.push_back(1e3 * point.z);
      force.y.push_back(point.force / 1e3);
      z_low = std::min(z_low, point.z);
      z_high = std::max(z_high, point.z);
    }
    plot::Series& statics = travel.series.emplace_back();
    statics.title = q.name;
    statics.width = 2.0;
    statics.mark = plot::Mark::line_and_points;
    for (size_t j = 0; j < file.request.pressures.size(); ++j) {
      statics.x.push_back(file.request.pressures[j] / 1e3);
      statics.y.push_back(1e3 * q.static_travel[j]);
    }
  }
  if (z_low < z_high) {
    const auto load_force = [&base](double z) {
      return (base.load().stiffness * z - base.load().mass * model::standard_gravity) / 1e3;
    };
    envelope.series.push_back({"load line k1 z - m1 g",
                               {1e3 * z_low, 1e3 * z_high},
                               {load_force(z_low), load_force(z_high)},
                               plot::Stroke::dashed,
                               plot::Mark::line,
                               1.5,
                               "#000"});
  }
  plot::Figure figure;
  figure.panel_height = 400.0;
  figure.panels = {envelope, travel};
  return plot::html(figure);
}

} // namespace

QualifyFile load_qualify_file(const std::string& path) {
  file::YamlMap root = file::YamlMap::load_file(path);
  QualifyFile q;
  q.name = root.text("name");
  // The name is the default output folder (out/qualify/NAME) and a geometry's name a field of qualification.csv.
  if (!is_plain_name(q.name)) root.fail("name", plain_name_rule(q.name));
  const fs::path plant = root.text("plant");
  q.plant_path = (plant.is_absolute() ? plant : fs::path(path).parent_path() / plant).lexically_normal().string();
  if (!fs::is_regular_file(q.plant_path)) root.fail("plant", "no file at " + q.plant_path);
  file::YamlMap move = root.map("move");
  q.request.move_from = move.within("from", 0.0, 0.2);
  q.request.move_to = move.within("to", 0.0, 0.2);
  if (!(q.request.move_to > q.request.move_from)) move.fail("to", "must lie above from (the inflation's target)");
  move.finish();
  q.request.pressures = root.numbers("pressures");
  for (const double p : q.request.pressures)
    if (!(p > 0.0)) root.fail("pressures", "must be positive relative pressures in Pa");
  q.request.feasibility_threshold = root.within("feasibility_threshold", 0.05, 1.0, 0.8);
  q.base = std::make_shared<const model::Plant>(file::load_plant(q.plant_path));
  const auto* base_geometry = dynamic_cast<const model::GeometryMap*>(&q.base->maps());
  for (int k = 0; root.has_item("geometries", k); ++k) {
    file::YamlMap item = root.item("geometries", k);
    model::ChamberGeometry g = base_geometry != nullptr ? base_geometry->geometry() : model::ChamberGeometry{};
    const std::string name = item.text("name");
    if (!is_plain_name(name)) item.fail("name", plain_name_rule(name));
    g.width = item.positive("width");
    g.length = item.positive("length");
    g.chambers = item.integer("chambers", 1);
    if (g.chambers < 1) item.fail("chambers", "must be at least 1");
    // The fabric, the tubing and the pressure range come from the plant unless the geometry names its own.
    const bool needs_own = base_geometry == nullptr;
    if (needs_own || item.has("strain")) g.strain = item.not_negative("strain");
    if (needs_own || item.has("dead_volume")) g.dead_volume = item.positive("dead_volume");
    if (needs_own || item.has("max_pressure")) g.max_pressure = item.positive("max_pressure");
    item.finish();
    if (q.request.move_to >= g.chambers * g.length * (1.0 - 2.0 / M_PI))
      item.fail("length", "the move's target lies beyond this geometry's travel limit");
    q.geometries.emplace_back(name, g);
  }
  if (q.geometries.empty()) root.fail("geometries", "must list at least one geometry");
  root.finish();
  return q;
}

std::string number_or_none(double value, const char* format) {
  if (!std::isfinite(value)) return "none";
  char text[48];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

void write_qualify_report(const std::string& out, const QualifyFile& file, const std::vector<Qualification>& results) {
  const model::Plant& base = *file.base;
  {
    std::ostringstream csv;
    csv << "geometry,chambers,width_m,length_m,travel_limit_m,peak_force_N,shortest_inflation_s,shortest_deflation_s";
    // The pressure in a name as 100000, not exact_text's 1e+05.
    for (const double p : file.request.pressures) csv << fmt::format(",static_travel_at_{}_Pa_m", p);
    csv << "\n";
    for (const Qualification& q : results) {
      csv << csv_field(q.name) << "," << q.geometry.chambers;
      for (const double value : {q.geometry.width, q.geometry.length, q.travel_limit, q.peak_force,
                                 q.shortest_inflation, q.shortest_deflation})
        csv << "," << common::exact_text(value);
      for (const double z : q.static_travel) csv << "," << common::exact_text(z);
      csv << "\n";
    }
    common::write_file(out + "/qualification.csv", csv.str());
  }
  { // The envelope plot's data; the static travel plot's is qualification.csv's static_travel_at_* columns.
    std::ostringstream csv;
    csv << "geometry,z_m,F_N\n";
    for (const Qualification& q : results)
      for (const EnvelopePoint& point : q.envelope)
        csv << csv_field(q.name) << "," << common::exact_text(point.z) << "," << common::exact_text(point.force)
            << "\n";
    common::write_file(out + "/envelope.csv", csv.str());
  }
  const std::string plots = qualification_plots(file, base, results);
  std::ostringstream html;
  html
      << html_page_start(file.name) << "<h1>Geometry qualification: " << escape(file.name)
      << "</h1>\n<p>On the rig of <code>" << escape(file.plant_path) << "</code> (load m1 = " << base.load().mass
      << " kg, k1 = " << base.load().stiffness
      << " N/m; its valve and supply), maps from the geometry model (circular arcs with fabric strain). Fastest "
         "feasible T: the shortest transition of the move "
      << file.request.move_from * 1e3 << " &lt;-&gt; " << file.request.move_to * 1e3
      << " mm whose feedforward flow stays under " << 100 * file.request.feasibility_threshold
      << " % of the valve's (paper section 5.3). Data: <a href=\"qualification.csv\">qualification.csv</a>, "
         "<a href=\"envelope.csv\">envelope.csv</a>.</p>\n"
      << "<table class=\"numbers\"><tr><th>geometry</th><th>w x L0 [mm]</th><th>chambers</th><th>travel limit [mm]</th>"
         "<th>peak force [N]</th><th>fastest T inflation [s]</th><th>fastest T deflation [s]</th>";
  for (const double p : file.request.pressures) html << "<th>static travel at " << p / 1e3 << " kPa [mm]</th>";
  html << "</tr>\n";
  for (const Qualification& q : results) {
    html << "<tr><td>" << escape(q.name) << "</td><td>" << q.geometry.width * 1e3 << " x " << q.geometry.length * 1e3
         << "</td><td>" << q.geometry.chambers << "</td><td>" << number_or_none(q.travel_limit * 1e3, "%.1f")
         << "</td><td>" << number_or_none(q.peak_force, "%.0f") << "</td><td>"
         << number_or_none(q.shortest_inflation, "%.3f") << "</td><td>" << number_or_none(q.shortest_deflation, "%.3f")
         << "</td>";
    for (const double z : q.static_travel) html << "<td>" << number_or_none(z * 1e3, "%.2f") << "</td>";
    html << "</tr>\n";
  }
  html << "</table>\n<p>\"none\": no T up to 60 s fits, or the load line does not meet the map at that pressure.</p>\n"
       << "<h2>Force-travel envelope and static travel</h2>\n"
       << plots << "\n"
       << html_page_end;
  common::write_file(out + "/report.html", html.str());
}

} // namespace pta::harness
