// What `pta-harness diagnose` (and pta.diagnose) leaves in its folder: diagnosis.json, the extended plant file, the
// replay and evidence CSVs and the report (docs/diagnosis.md).

#include "harness/diagnosis/diagnosis_files.hpp"
#include "common/file_output.hpp"
#include "diagnose/candidates.hpp"
#include "diagnose/diagnose.hpp"
#include "emulator/command_line.hpp"
#include "emulator/plant_effects.hpp"
#include "harness/diagnosis/recording_reader.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/report/escape.hpp"
#include "harness/report/html_page.hpp"
#include "harness/report/plot.hpp"
#include "model/file/plant_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <sstream>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

namespace pta::harness {

std::string extended_plant_text(const std::string& plant_path, const std::map<std::string, double>& effects,
                                const std::string& comment) {
  std::ifstream in(plant_path);
  std::string text, line;
  bool in_effects = false;
  while (std::getline(in, line)) {
    if (line.rfind("effects:", 0) == 0) in_effects = true;
    else if (in_effects && !line.empty() && line[0] != ' ' && line[0] != '#') in_effects = false;
    if (!in_effects) text += line + "\n";
  }
  if (effects.empty()) return text;
  text += "# " + comment + ". Units: docs/scenario-file.md, emulator.effects.\neffects:\n";
  for (const auto& [name, value] : effects) {
    text += "  " + name + ": " + emulator::exact_text(value);
    if (const std::string unit = unit_of(name); !unit.empty()) text += "  # " + unit;
    text += "\n";
  }
  return text;
}

std::string unit_of(const std::string& effect) {
  const diagnose::Candidate* c = diagnose::candidate_named(effect);
  return c == nullptr ? "" : std::string(c->unit);
}

namespace {

using emulator::exact_text;

nlohmann::json agreement_json(const diagnose::Agreement& a) {
  return {{"fit_z_percent", a.fit_z}, {"fit_p_rel_percent", a.fit_p}, {"rms_z_m", a.rms_z},  {"max_z_m", a.max_z},
          {"rms_p_rel_Pa", a.rms_p},  {"max_p_rel_Pa", a.max_p},      {"samples", a.samples}};
}

nlohmann::json diagnosis_json(const diagnose::Diagnosis& d, const diagnose::Options& options,
                              const std::string& recording, const std::string& plant,
                              const std::optional<FrameLogContent>& log) {
  nlohmann::json causes = nlohmann::json::array(), rounds = nlohmann::json::array(), ranking = nlohmann::json::array();
  for (const diagnose::Cause& c : d.causes)
    causes.push_back({{"effect", c.effect},
                      {"value", c.value},
                      {"uncertainty", c.uncertainty},
                      {"unit", unit_of(c.effect)},
                      {"share_of_nominal_misfit", c.share}});
  for (const diagnose::Round& r : d.rounds) {
    nlohmann::json fits = nlohmann::json::array();
    for (const diagnose::CandidateFit& f : r.fits)
      fits.push_back({{"effect", f.effect},
                      {"value", f.values.back()},
                      {"uncertainty", f.uncertainties.back()},
                      {"unit", unit_of(f.effect)},
                      {"fitted_with", f.effects},
                      {"values", f.values},
                      {"excited", f.excited},
                      {"fitted", f.fitted},
                      {"screen_rank", f.screen_rank},
                      {"aic", f.aic},
                      {"bic", f.bic},
                      {"validation_rms_z_m", f.rms_z},
                      {"validation_rms_p_rel_Pa", f.rms_p},
                      {"validation_rms_ratio", f.rms_ratio},
                      {"significance_standard_errors", f.significance},
                      {"counts", f.counts}});
    rounds.push_back({{"left_out", r.left_out},
                      {"reference", r.reference},
                      {"reference_aic", r.reference_aic},
                      {"reference_bic", r.reference_bic},
                      {"chosen", r.chosen},
                      {"fits", fits}});
  }
  if (!d.rounds.empty()) ranking = rounds.front()["fits"];
  nlohmann::json alternatives = nlohmann::json::array();
  for (const diagnose::Alternative& a : d.alternatives)
    alternatives.push_back({{"replaces", a.replaces},
                            {"by", a.by},
                            {"effects", a.effects},
                            {"values", a.values},
                            {"validation_rms_z_m", a.rms_z},
                            {"validation_rms_p_rel_Pa", a.rms_p},
                            {"separated_by", a.separation}});
  nlohmann::json phases = nlohmann::json::object();
  for (const diagnose::PhaseAgreement& p : d.phases) phases[p.phase] = agreement_json(p.agreement);
  nlohmann::json correlations = nlohmann::json::array();
  for (const diagnose::SignatureCorrelation& c : d.evidence.correlations)
    correlations.push_back({{"signature", c.signature},
                            {"suggests", c.suggests},
                            {"mechanical", c.mechanical},
                            {"pneumatic", c.pneumatic}});
  nlohmann::json gaps = nlohmann::json::array();
  for (const diagnose::Gap& g : d.gaps)
    gaps.push_back({{"after_s", g.start}, {"duration_s", g.duration}, {"missing_samples", g.missing}});
  nlohmann::json blocks = nlohmann::json::array();
  for (const diagnose::Block& b : d.blocks) blocks.push_back({{"start_s", b.start}, {"duration_s", b.duration}});
  nlohmann::json drift = nullptr;
  if (d.drift)
    drift = {{"effect", d.drift->effect},
             {"unit", unit_of(d.drift->effect)},
             {"values", d.drift->values},
             {"uncertainties", d.drift->uncertainties},
             {"times_s", d.drift->times},
             {"rate_per_s", d.drift->rate},
             {"validation_rms_z_m", d.drift->rms_z},
             {"validation_rms_p_rel_Pa", d.drift->rms_p}};
  nlohmann::json frame_log = nullptr;
  if (log)
    frame_log = {{"format", log->format},
                 {"interface", log->interface},
                 {"skipped",
                  {{"error_frames", log->error_frames},
                   {"remote_frames", log->remote_frames},
                   {"fd_frames", log->fd_frames},
                   {"other_interface_frames", log->other_interface_frames}}}};
  return {{"recording", recording},
          {"plant", plant},
          {"frame_log", frame_log},
          {"gaps", gaps},
          {"breakaways", {{"count", d.breakaways}, {"cut", d.breakaways_cut}}},
          {"blocks", blocks},
          {"period_s", d.period},
          {"verdict", diagnose::to_string(d.verdict)},
          {"noise_floor", {{"z_m", d.floor_z}, {"p_rel_Pa", d.floor_p}}},
          {"floor_multiple", options.floor_multiple},
          {"remains", d.remains},
          {"drift", drift},
          {"next_step", d.next_step},
          {"causes", causes},
          {"ambiguous", d.ambiguous},
          {"separation", d.separation},
          {"alternatives", alternatives},
          {"ranking", ranking},
          {"rounds", rounds},
          {"validation", {{"before", agreement_json(d.before)}, {"after", agreement_json(d.after)}}},
          {"nominal_replay", phases},
          {"evidence",
           {{"mechanical_error_rms_N", d.evidence.mechanical_rms},
            {"pneumatic_error_rms_Pa_per_s", d.evidence.pneumatic_rms},
            {"whiteness_z", d.evidence.whiteness_z},
            {"whiteness_p_rel", d.evidence.whiteness_p},
            {"correlations", correlations}}},
          {"residual_scale", {{"z_m", d.scale_z}, {"p_rel_Pa", d.scale_p}}}};
}

void write_replay_csv(const std::string& path, const diagnose::Recording& r, const diagnose::Diagnosis& d) {
  std::ostringstream out;
  out << "t_s,v,z_m,p_rel_Pa,z_nominal_m,p_rel_nominal_Pa,z_extended_m,p_rel_extended_Pa\n";
  const auto value = [](double x) { return std::isnan(x) ? std::string() : exact_text(x); };
  for (size_t k = 0; k < r.size(); ++k)
    out << exact_text(r.t[k]) << ',' << exact_text(r.v[k]) << ',' << exact_text(r.z[k]) << ',' << exact_text(r.p_rel[k])
        << ',' << value(d.nominal_prediction.z[k]) << ',' << value(d.nominal_prediction.p_rel[k]) << ','
        << value(d.extended_prediction.z[k]) << ',' << value(d.extended_prediction.p_rel[k]) << '\n';
  common::write_file(path, out.str());
}

/// The nominal model's equation errors beside the signals they follow (the report's signature plots).
void write_evidence_csv(const std::string& path, const diagnose::Recording& r, const diagnose::Diagnosis& d) {
  std::ostringstream out;
  out << "t_s,v,z_m,p_rel_Pa,z_dot_m_per_s,mechanical_error_N,pneumatic_error_Pa_per_s\n";
  const diagnose::Evidence& e = d.evidence;
  for (size_t i = 0; i < e.mechanical_error.size(); ++i) {
    const size_t k = e.first_sample + i;
    out << exact_text(r.t[k]) << ',' << exact_text(r.v[k]) << ',' << exact_text(r.z[k]) << ',' << exact_text(r.p_rel[k])
        << ',' << exact_text(e.velocity[i]) << ',' << exact_text(e.mechanical_error[i]) << ','
        << exact_text(e.pneumatic_error[i]) << '\n';
  }
  common::write_file(path, out.str());
}

/// The recording against the nominal and the extended model, and their residuals, over time.
std::string replay_plots(const diagnose::Recording& r, const diagnose::Diagnosis& d) {
  const auto scaled = [](const std::vector<double>& values, double factor) {
    std::vector<double> out(values.size());
    std::transform(values.begin(), values.end(), out.begin(), [factor](double x) { return factor * x; });
    return out;
  };
  const auto residual = [](const std::vector<double>& model, const std::vector<double>& measured, double factor) {
    std::vector<double> out(measured.size(), NAN);
    for (size_t k = 0; k < measured.size() && k < model.size(); ++k) out[k] = factor * (model[k] - measured[k]);
    return out;
  };
  // Each channel against both models, in the plot's unit, then both models' residuals.
  const auto models_panel = [&](const char* y_label, const std::vector<double>& measured,
                                const std::vector<double>& nominal, const std::vector<double>& extended,
                                double factor) {
    return plot::Panel{
        "",
        y_label,
        {{"measured", r.t, scaled(measured, factor), plot::Stroke::solid, plot::Mark::line, 2.0, ""},
         {"nominal model", r.t, scaled(nominal, factor), plot::Stroke::solid, plot::Mark::line, 1.5, ""},
         {"extended model", r.t, scaled(extended, factor), plot::Stroke::dashed, plot::Mark::line, 1.5, ""}},
        std::nullopt,
        {},
        {}};
  };
  const auto residuals_panel = [&](const char* x_label, const char* y_label, const std::vector<double>& measured,
                                   const std::vector<double>& nominal, const std::vector<double>& extended,
                                   double factor) {
    return plot::Panel{
        .x_label = x_label,
        .y_label = y_label,
        .series = {
            {"nominal", r.t, residual(nominal, measured, factor), plot::Stroke::solid, plot::Mark::line, 1.2, ""},
            {"extended", r.t, residual(extended, measured, factor), plot::Stroke::solid, plot::Mark::line, 1.2, ""}}};
  };
  const diagnose::Prediction& nominal = d.nominal_prediction;
  const diagnose::Prediction& extended = d.extended_prediction;
  plot::Figure figure;
  figure.panel_height = 250.0;
  figure.shared_x = true;
  figure.panels = {models_panel("position [mm]", r.z, nominal.z, extended.z, 1e3),
                   models_panel("pressure [kPa]", r.p_rel, nominal.p_rel, extended.p_rel, 1e-3),
                   residuals_panel("", "z residual [um]", r.z, nominal.z, extended.z, 1e6),
                   residuals_panel("t [s]", "p residual [Pa]", r.p_rel, nominal.p_rel, extended.p_rel, 1.0)};
  return plot::html(figure);
}

/// Signatures: the nominal model's equation errors against the signals the candidates' errors follow.
std::string signature_plots(const diagnose::Recording& r, const diagnose::Evidence& e) {
  std::vector<double> travel, pressure, velocity, mechanical, pneumatic;
  for (size_t i = 0; i < e.mechanical_error.size(); ++i) {
    const size_t k = e.first_sample + i;
    travel.push_back(1e3 * r.z[k]);
    pressure.push_back(r.p_rel[k] / 1e3);
    velocity.push_back(1e3 * e.velocity[i]);
    mechanical.push_back(e.mechanical_error[i]);
    pneumatic.push_back(e.pneumatic_error[i] / 1e3);
  }
  const auto dots = [](std::vector<double> x, std::vector<double> y) {
    return plot::Series{"", std::move(x), std::move(y), plot::Stroke::solid, plot::Mark::dots, 1.0, ""};
  };
  plot::Figure figure;
  figure.columns = 3;
  figure.panel_height = 340.0;
  figure.panels.push_back(
      {.x_label = "velocity [mm/s]", .y_label = "mechanical error [N]", .series = {dots(velocity, mechanical)}});
  figure.panels.push_back(
      {.x_label = "travel [mm]", .y_label = "mechanical error [N]", .series = {dots(travel, mechanical)}});
  figure.panels.push_back(
      {.x_label = "pressure [kPa]", .y_label = "pneumatic error [kPa/s]", .series = {dots(pressure, pneumatic)}});
  return plot::html(figure);
}

/// The verdict, the recording, the causes with their share, the noise floor and what remains.
void write_verdict(std::ostream& out, const std::string& recording, const diagnose::Diagnosis& d,
                   const diagnose::Options& options, const std::optional<FrameLogContent>& log) {
  out << "<h1>Diagnosis: " << escape(diagnose::to_string(d.verdict)) << "</h1>\n<p>Recording <code>"
      << escape(recording) << "</code>, period " << d.period << " s; <a href=\"diagnosis.json\">diagnosis.json</a>, "
      << "<a href=\"plant.yaml\">plant.yaml</a>, <a href=\"replay.csv\">replay.csv</a>.</p>\n";
  if (log) out << "<p>" << escape(describe(*log)) << ".</p>\n";
  if (!d.gaps.empty()) out << "<p>" << escape(describe_gaps(d.gaps)) << ".</p>\n";
  if (d.breakaways > 0) out << "<p>" << escape(describe_breakaways(d)) << ".</p>\n";
  if (d.blocks.size() > 1) out << "<p>" << escape(describe_blocks(d.blocks)) << ".</p>\n";
  out << "<ul>\n";
  for (const diagnose::Cause& c : d.causes)
    out << "<li><b>" << escape(c.effect) << "</b> = " << c.value << " &plusmn; " << c.uncertainty << " "
        << escape(unit_of(c.effect)) << ": explains " << std::lround(100 * c.share)
        << " % of the nominal misfit</li>\n";
  if (d.causes.empty() && d.remains.empty())
    out << "<li>No discrepancy: the nominal model fits to the noise floor.</li>\n";
  out << "</ul>\n<p>Noise floor, from the recording: z " << d.floor_z * 1e6 << " um, p_rel " << d.floor_p
      << " Pa; a model fits when its validation RMS is within " << options.floor_multiple << " floors.</p>\n";
  if (!d.remains.empty()) out << "<p><b>Unexplained</b>: " << escape(d.remains) << "</p>\n";
  if (!d.next_step.empty()) out << "<p><b>Next step</b>: " << escape(d.next_step) << "</p>\n";
}

/// The sets the data cannot tell from the one named, and what would separate them.
void write_alternatives(std::ostream& out, const diagnose::Diagnosis& d, const diagnose::Options& options) {
  if (!d.alternatives.empty()) {
    out << "<p>The data cannot tell these sets from the one named (one cause replaced by a candidate that counts in "
           "its place, the validation RMS within "
        << std::lround(100 * options.ambiguity) << " % of the named set's):</p>\n<table><tr><th>set</th>"
        << "<th>validation RMS z</th><th>validation RMS p_rel</th><th>what would separate them</th></tr>\n";
    for (const diagnose::Alternative& a : d.alternatives) {
      out << "<tr><td>";
      for (size_t i = 0; i < a.effects.size(); ++i)
        out << (i > 0 ? ", " : "") << "<code>" << escape(a.effects[i]) << "</code> = " << a.values[i];
      out << "</td><td>" << a.rms_z * 1e6 << " um</td><td>" << a.rms_p << " Pa</td><td><code>" << escape(a.replaces)
          << "</code> vs <code>" << escape(a.by) << "</code>: " << escape(a.separation) << "</td></tr>\n";
    }
    out << "</table>\n";
  }
}

/// The gain on the validation segments, the replay's plots and the nominal model by phase.
void write_gain_and_replay(std::ostream& out, const diagnose::Recording& samples, const diagnose::Diagnosis& d) {
  out << "<h2>Gain on the validation segments</h2>\n<table><tr><th>model</th><th>fit z</th><th>fit p_rel</th>"
         "<th>RMS z</th><th>RMS p_rel</th></tr>\n";
  for (const auto& [name, a] : {std::pair{"nominal", d.before}, std::pair{"extended", d.after}})
    out << "<tr><td>" << name << "</td><td>" << a.fit_z << " %</td><td>" << a.fit_p << " %</td><td>" << a.rms_z * 1e6
        << " um</td><td>" << a.rms_p << " Pa</td></tr>\n";
  out << "</table>\n<h2>Replay</h2>\n<p>Multiple shooting: every "
      << "segment starts from the measured state; "
         "one in three is held out for validation.</p>\n";
  out << replay_plots(samples, d) << "\n";
  out << "<h3>Nominal model by phase (all segments)</h3>\n<table><tr><th>phase</th><th>samples</th><th>fit z</th>"
         "<th>RMS z</th><th>max z</th><th>fit p_rel</th><th>RMS p_rel</th><th>max p_rel</th></tr>\n";
  for (const diagnose::PhaseAgreement& p : d.phases) {
    const diagnose::Agreement& a = p.agreement;
    out << "<tr><td>" << p.phase << "</td><td>" << a.samples << "</td><td>" << a.fit_z << " %</td><td>" << a.rms_z * 1e6
        << " um</td><td>" << a.max_z * 1e6 << " um</td><td>" << a.fit_p << " %</td><td>" << a.rms_p << " Pa</td><td>"
        << a.max_p << " Pa</td></tr>\n";
  }
  out << "</table>\n";
}

/// The nominal model's equation errors, their plots and the signatures they correlate with.
void write_evidence(std::ostream& out, const diagnose::Recording& samples, const diagnose::Diagnosis& d) {
  out << "<h2>Evidence: equation errors of the nominal model</h2>\n<p>Mechanical (eq 2) RMS "
      << d.evidence.mechanical_rms << " N, pneumatic (eq 7 with eq 9) RMS " << d.evidence.pneumatic_rms
      << " Pa/s. Replay residual autocorrelations outside the 99 % band (lags 1-50): z " << 100 * d.evidence.whiteness_z
      << " %, p_rel " << 100 * d.evidence.whiteness_p
      << " %. Friction shows as a step of the mechanical error at zero "
         "velocity, a stiffness or force error as its slope over travel, a leak or a wrong exponent in the pneumatic "
         "error over pressure.</p>\n"
      << signature_plots(samples, d.evidence)
      << "\n<table><tr><th>signature</th><th>suggests</th>"
         "<th>correlation, mechanical</th><th>correlation, pneumatic</th></tr>\n";
  for (const diagnose::SignatureCorrelation& c : d.evidence.correlations)
    out << "<tr><td>" << escape(c.signature) << "</td><td>" << escape(c.suggests) << "</td><td>" << c.mechanical
        << "</td><td>" << c.pneumatic << "</td></tr>\n";
  out << "</table>\n";
}

/// Each round of the search: its reference and every candidate tried on it.
void write_rounds(std::ostream& out, const diagnose::Diagnosis& d, const diagnose::Options& options) {
  for (size_t k = 0; k < d.rounds.size(); ++k) {
    const diagnose::Round& r = d.rounds[k];
    out << "<h2>Round " << k + 1 << ": candidates added to the "
        << (r.reference.empty() ? "nominal model" : "model with ");
    for (const std::string& e : r.reference) out << escape(e) << " ";
    if (!r.left_out.empty()) out << "(" << escape(r.left_out) << " left out)";
    out << "</h2>\n<p>Reference: AIC " << r.reference_aic << ", BIC " << r.reference_bic
        << ". A candidate counts when "
           "its validation RMS (both channels, scaled) is at most "
        << std::lround(100 * (1.0 - options.margin)) << " % of the reference's and its value stands at least "
        << options.significance << " standard errors from the reference's. The " << options.full_fits
        << " candidates its screen ranks first are fitted in full; the rest stay at their scan's best.</p>\n"
           "<table><tr><th>candidate</th><th>value</th><th>&plusmn;</th><th>BIC</th><th>validation RMS z</th>"
           "<th>validation RMS p_rel</th><th>ratio</th><th>standard errors from reference</th><th>counts</th></tr>\n";
    for (const diagnose::CandidateFit& f : r.fits)
      out << "<tr><td>" << escape(f.effect) << "</td><td>" << f.values.back() << " " << escape(unit_of(f.effect))
          << "</td><td>" << f.uncertainties.back() << "</td><td>" << f.bic << "</td><td>" << f.rms_z * 1e6
          << " um</td><td>" << f.rms_p << " Pa</td><td>" << f.rms_ratio << "</td><td>" << f.significance << "</td><td"
          << (f.counts     ? " class=\"yes\">yes"
              : !f.excited ? ">not excited"
              : !f.fitted  ? ">screened out"
                           : ">no")
          << "</td></tr>\n";
    out << "</table>\n";
  }
}

void write_report(const std::string& folder, const std::string& recording, const diagnose::Recording& samples,
                  const diagnose::Diagnosis& d, const diagnose::Options& options,
                  const std::optional<FrameLogContent>& log) {
  std::ostringstream out;
  out << html_page_start("diagnosis of " + recording);
  write_verdict(out, recording, d, options, log);
  write_alternatives(out, d, options);
  write_gain_and_replay(out, samples, d);
  write_evidence(out, samples, d);
  write_rounds(out, d, options);
  out << html_page_end;
  common::write_file(folder + "/report.html", out.str());
}

} // namespace

DiagnosisFiles diagnose_into_folder(const DiagnoseRequest& request,
                                    const std::function<void(const std::string&)>& progress) {
  const OutputFolder folder(request.out, {request.recording, request.plant});
  const model::Plant plant = file::load_plant(request.plant);
  diagnose::Model nominal{&plant, {}, {}};
  const std::map<std::string, double> plant_effects = emulator::plant_effects(request.plant);
  emulator::apply_effects(plant_effects, nominal.conditions);
  const RecordingFile file = read_recording(request.recording, request.interface);
  const diagnose::Recording& recording = file.recording;
  if (file.frame_log) progress(describe(*file.frame_log));
  progress(fmt::format("{}: {} samples; fitting {}", request.recording, recording.size(),
                       request.fit.candidates.empty() ? "every candidate" : "the candidates asked for"));
  DiagnosisFiles files{diagnose::diagnose(nominal, recording, request.fit, progress), "", file.frame_log};
  const diagnose::Diagnosis& d = files.diagnosis;
  files.json = diagnosis_json(d, request.fit, request.recording, request.plant, file.frame_log).dump(2);
  {
    std::ostringstream json;
    json << files.json << '\n';
    common::write_file(request.out + "/diagnosis.json", json.str());
  }
  std::map<std::string, double> effects = plant_effects;
  for (const diagnose::Cause& c : d.causes) effects[c.effect] = c.value;
  common::write_file(request.out + "/plant.yaml",
                     extended_plant_text(request.plant, effects,
                                         "Fitted by pta-harness diagnose (diagnosis.json): the rig's departures from "
                                         "the nominal model above, which pta-emulator runs and a controller "
                                         "compensates where its file's `compensate` names them"));
  write_replay_csv(request.out + "/replay.csv", d.diagnosed, d);
  write_evidence_csv(request.out + "/evidence.csv", d.diagnosed, d);
  write_report(request.out, request.recording, d.diagnosed, d, request.fit, file.frame_log);
  return files;
}

std::string describe_gaps(const std::vector<diagnose::Gap>& gaps) {
  size_t missing = 0;
  std::string list;
  for (const diagnose::Gap& g : gaps) {
    missing += g.missing;
    list += fmt::format("{}{} after t = {:.6g} s", list.empty() ? "" : ", ", g.missing, g.start);
  }
  return fmt::format("gaps: {} samples missing in {} gaps ({}); no segment spans one", missing, gaps.size(), list);
}

std::string describe_breakaways(const diagnose::Diagnosis& d) {
  return fmt::format("stick-slip: {} breakaways in the travel, {}", d.breakaways,
                     d.breakaways_cut ? "cut out of the segments" : "replayed (--cut-breakaways cuts them out)");
}

std::string describe_blocks(const std::vector<diagnose::Block>& blocks) {
  std::string list;
  double total = 0.0;
  for (const diagnose::Block& b : blocks) {
    total += b.duration;
    list += fmt::format("{}{:.6g}-{:.6g} s", list.empty() ? "" : ", ", b.start, b.start + b.duration);
  }
  return fmt::format("diagnosed on {} blocks, {:.6g} s in all, spread over the recording ({}); every figure below is "
                     "of them",
                     blocks.size(), total, list);
}

std::string describe(const FrameLogContent& log) {
  return fmt::format("frame log ({}): interface {}; skipped {} error, {} remote, {} CAN FD frames and {} of other "
                     "interfaces",
                     log.format, log.interface, log.error_frames, log.remote_frames, log.fd_frames,
                     log.other_interface_frames);
}

} // namespace pta::harness
