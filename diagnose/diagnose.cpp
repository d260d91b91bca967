#include "diagnose/diagnose.hpp"

#include "diagnose/candidates.hpp"

#include "common/text_digits.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

namespace pta::diagnose {
namespace {

double& field_of(emulator::RigConditions& conditions, std::string_view effect) {
  return emulator::condition_named(effect)->field(conditions);
}

/// A candidate's value at the fit's coordinate theta: 0 and 1 are the ends of its range, beyond them it is held.
double value_at(const Candidate& c, double theta) {
  theta = std::clamp(theta, 0.0, 1.0);
  return c.logarithmic ? std::exp(std::log(c.lower) + theta * (std::log(c.upper) - std::log(c.lower)))
                       : c.lower + theta * (c.upper - c.lower);
}
double theta_of(const Candidate& c, double value) {
  return c.logarithmic ? (std::log(value) - std::log(c.lower)) / (std::log(c.upper) - std::log(c.lower))
                       : (value - c.lower) / (c.upper - c.lower);
}

/// The residuals of the model with the parameters at theta.
struct Evaluation {
  std::vector<double> residuals;
  std::vector<size_t> segment_ends;
  [[nodiscard]] double cost() const {
    double sum = 0.0;
    for (double r : residuals) sum += r * r;
    return residuals.empty() ? 0.0 : sum / static_cast<double>(residuals.size());
  }
  /// RMS of the z and p_rel residuals, unscaled (m, Pa).
  [[nodiscard]] std::pair<double, double> channel_rms(const ShootingData& data) const {
    double z = 0.0, p = 0.0;
    for (size_t k = 0; k + 1 < residuals.size(); k += 2) {
      z += residuals[k] * residuals[k];
      p += residuals[k + 1] * residuals[k + 1];
    }
    const double samples = std::max(1.0, static_cast<double>(residuals.size() / 2));
    return {std::sqrt(z / samples) * data.scale_z, std::sqrt(p / samples) * data.scale_p};
  }
};

/// The nominal model with some candidates set: what one fit varies.
struct Parametrised {
  const Model& base;
  const ShootingData& data;
  std::vector<const Candidate*> parameters;

  [[nodiscard]] Model at(const Eigen::VectorXd& theta) const {
    Model m = base;
    for (size_t i = 0; i < parameters.size(); ++i)
      field_of(m.conditions, parameters[i]->effect) = value_at(*parameters[i], theta[static_cast<Eigen::Index>(i)]);
    return m;
  }
  [[nodiscard]] Evaluation evaluate(const Eigen::VectorXd& theta, bool validation) const {
    Evaluation e;
    residuals(at(theta), data, validation, e.residuals, e.segment_ends);
    return e;
  }
};

/// Output error on the estimation segments, for Eigen's Levenberg-Marquardt (MINPACK's lmder).
struct OutputError {
  const Parametrised& problem;
  int value_count;
  /// Of theta (the range is 1), for the central-difference Jacobian: wide, because the replay's cost is rough at
  /// small scales where friction makes the mechanics stiff (a sticking mass), and central, so that the width does
  /// not shift the minimum.
  static constexpr double step = 1e-2;

  [[nodiscard]] int inputs() const { return static_cast<int>(problem.parameters.size()); }
  [[nodiscard]] int values() const { return value_count; }
  int operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& f) const {
    const Evaluation e = problem.evaluate(theta, false);
    f = Eigen::Map<const Eigen::VectorXd>(e.residuals.data(), static_cast<Eigen::Index>(e.residuals.size()));
    return 0;
  }
  int df(const Eigen::VectorXd& theta, Eigen::MatrixXd& jacobian) const {
    Eigen::VectorXd up, down;
    jacobian.resize(value_count, theta.size());
    for (Eigen::Index i = 0; i < theta.size(); ++i) {
      // Inside the range, so that the clamp at its ends does not flatten the difference.
      Eigen::VectorXd high = theta, low = theta;
      high[i] = std::min(theta[i] + step, 1.0);
      low[i] = std::max(theta[i] - step, 0.0);
      if (high[i] - low[i] < step) (high[i] >= 1.0 ? low[i] : high[i]) = (high[i] >= 1.0 ? 1.0 - step : step);
      (*this)(high, up);
      (*this)(low, down);
      jacobian.col(i) = (up - down) / (high[i] - low[i]);
    }
    return 0;
  }
};

struct Criteria {
  double aic = 0.0, bic = 0.0;
};
Criteria criteria(const Evaluation& e, size_t parameters) {
  const auto n = static_cast<double>(e.residuals.size());
  const double v = std::max(e.cost(), 1e-300);
  const auto k = static_cast<double>(parameters);
  return {n * std::log(v) + 2.0 * k, n * std::log(v) + k * std::log(n)};
}

/// What a round starts from: the model with the causes found so far, judged on the validation segments.
struct Reference {
  Model model;
  std::vector<const Candidate*> causes;
  std::vector<double> values;
  double validation_cost = 0.0;
  std::vector<double> uncertainties; ///< of the fit the values come from; empty: none
};

/// The value a model has for the candidate: its condition, where the plant file's polytropic exponent stands behind 0.
double nominal_value(const Model& m, const Candidate& c) {
  emulator::RigConditions conditions = m.conditions;
  const double value = field_of(conditions, c.effect);
  if (c.effect == "polytropic_exponent" && value == 0.0) return m.plant->gas().polytropic_exponent;
  return value;
}

/// What the cheap look at a candidate finds: the best of a coarse scan over its range and the cost a Gauss-Newton step
/// from there predicts, which ranks the candidates before the full fits.
struct Screen {
  Eigen::VectorXd theta;              ///< every parameter; the candidate's at the scan's best
  double lowest = 0.0, highest = 0.0; ///< of the scan's costs
  double predicted = 0.0;             ///< cost after one Gauss-Newton step in the candidate alone
  size_t rows = 0;                    ///< residuals of the estimation segments: the fit's value count
  bool excited = true;
};

Screen screen_candidate(const Reference& ref, const ShootingData& data, const Candidate& candidate,
                        const Options& options) {
  Parametrised problem{ref.model, data, ref.causes};
  problem.parameters.push_back(&candidate);
  const auto k = static_cast<Eigen::Index>(problem.parameters.size());
  Screen screen;
  screen.theta.resize(k);
  for (size_t i = 0; i < ref.causes.size(); ++i)
    screen.theta[static_cast<Eigen::Index>(i)] = theta_of(*ref.causes[i], ref.values[i]);

  // A coarse scan first: several effects (dead band, delay, a time constant) have more than one dip.
  double best_cost = INFINITY;
  double best_theta = 0.0;
  screen.lowest = INFINITY;
  std::vector<double> best_residuals;
  // A refinement (a breakaway beside the Coulomb level) splits what its base's value stands for alone: fitted without
  // it, the Coulomb level lies between the sliding friction and the breakaway force, and from there the breakaway's
  // fit stops at a few newtons, where stick-slip roughens the cost. So the refinement is scanned four times finer,
  // with its base at 100, 90, 80 and 70 % of its value: with only the base's value, 4 of 6 seeds of
  // diagnosis.names_coulomb_behind_stribeck_friction ended on the Coulomb level alone.
  const auto base = std::find_if(ref.causes.begin(), ref.causes.end(),
                                 [&](const Candidate* c) { return c->effect == candidate.refines; });
  const bool refines = base != ref.causes.end();
  const auto b = static_cast<Eigen::Index>(base - ref.causes.begin());
  const int points = refines ? 4 * (options.scan_points - 1) + 1 : options.scan_points;
  const std::vector<double> shares = refines ? std::vector{1.0, 0.9, 0.8, 0.7} : std::vector{1.0};
  double best_base = 0.0;
  for (const double share : shares)
    for (int s = 0; s < points; ++s) {
      if (refines) screen.theta[b] = theta_of(**base, ref.values[static_cast<size_t>(b)] * share);
      screen.theta[k - 1] = static_cast<double>(s) / (points - 1);
      Evaluation e = problem.evaluate(screen.theta, false);
      const double cost = e.cost();
      screen.lowest = std::min(screen.lowest, cost);
      screen.highest = std::max(screen.highest, cost);
      if (cost < best_cost) {
        best_cost = cost;
        best_theta = screen.theta[k - 1];
        best_base = refines ? screen.theta[b] : 0.0;
        best_residuals = std::move(e.residuals);
      }
    }
  if (refines) screen.theta[b] = best_base;
  screen.theta[k - 1] = best_theta;
  // Over its whole range the candidate moves the replay by less than 0.1 % of the misfit: nothing in the recording
  // shows it.
  screen.excited = screen.highest - screen.lowest > 1e-3 * screen.lowest;
  // The step a linearisation in the candidate takes from the scan's best: a small effect between two scan points (a
  // leak of a fifth of the first point) shows here though the scan's own points miss it.
  const double step = 0.5 / (points - 1);
  Eigen::VectorXd high = screen.theta, low = screen.theta;
  high[k - 1] = std::min(best_theta + step, 1.0);
  low[k - 1] = std::max(best_theta - step, 0.0);
  const Evaluation up = problem.evaluate(high, false), down = problem.evaluate(low, false);
  double gradient = 0.0, curvature = 0.0;
  for (size_t row = 0; row < best_residuals.size() && row < up.residuals.size() && row < down.residuals.size(); ++row) {
    const double slope = (up.residuals[row] - down.residuals[row]) / (high[k - 1] - low[k - 1]);
    gradient += slope * best_residuals[row];
    curvature += slope * slope;
  }
  screen.rows = best_residuals.size();
  const double rows = std::max<double>(1.0, static_cast<double>(best_residuals.size()));
  screen.predicted = curvature > 0.0 ? std::max(0.0, best_cost - gradient * gradient / curvature / rows) : best_cost;
  return screen;
}

/// The candidate fitted from its screen: with `full`, by Levenberg-Marquardt with its uncertainty; without, it stays
/// at the scan's best and is judged there (screened out: it cannot count).
CandidateFit fit_candidate(const Reference& ref, const ShootingData& data, const Candidate& candidate,
                           const Screen& screen, bool full, const Options& options) {
  Parametrised problem{ref.model, data, ref.causes};
  problem.parameters.push_back(&candidate);
  const auto k = static_cast<Eigen::Index>(problem.parameters.size());
  Eigen::VectorXd theta = screen.theta;

  CandidateFit fit;
  fit.effect = std::string(candidate.effect);
  for (const Candidate* p : problem.parameters) fit.effects.emplace_back(p->effect);
  fit.excited = screen.excited;
  fit.fitted = full && screen.excited;

  OutputError functor{problem, static_cast<int>(screen.rows)};
  if (fit.fitted) {
    Eigen::LevenbergMarquardt<OutputError> lm(functor);
    lm.parameters.maxfev = 40 * static_cast<int>(k);
    lm.parameters.xtol = 1e-6;
    lm.parameters.ftol = 1e-8;
    (void)lm.minimize(theta);
  }
  for (Eigen::Index i = 0; i < k; ++i) theta[i] = std::clamp(theta[i], 0.0, 1.0);

  const Evaluation estimation = problem.evaluate(theta, false);
  fit.estimation_cost = estimation.cost();
  const Criteria c = criteria(estimation, static_cast<size_t>(k));
  fit.aic = c.aic;
  fit.bic = c.bic;

  // Uncertainty: the sandwich (H^-1 B H^-1) with the segments as clusters, since the residuals within a segment are
  // far from independent and (J^T J)^-1 s^2 would claim a precision the data does not have. A candidate screened
  // out is not differentiated: its values stand without one.
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(estimation.residuals.size()), k);
  if (fit.fitted) functor.df(theta, jacobian);
  const Eigen::MatrixXd h = jacobian.transpose() * jacobian;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(k, k);
  size_t begin = 0;
  for (size_t end : estimation.segment_ends) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(k);
    for (size_t row = begin; row < end; ++row)
      g += jacobian.row(static_cast<Eigen::Index>(row)).transpose() * estimation.residuals[row];
    b += g * g.transpose();
    begin = end;
  }
  const Eigen::MatrixXd h_inverse = h.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd covariance = h_inverse * b * h_inverse;
  for (Eigen::Index i = 0; i < k; ++i) {
    const Candidate& p = *problem.parameters[static_cast<size_t>(i)];
    const double value = value_at(p, theta[i]);
    const double slope = (value_at(p, std::min(theta[i] + 1e-6, 1.0)) - value_at(p, std::max(theta[i] - 1e-6, 0.0))) /
                         (std::min(theta[i] + 1e-6, 1.0) - std::max(theta[i] - 1e-6, 0.0));
    fit.values.push_back(value);
    fit.uncertainties.push_back(std::sqrt(std::max(covariance(i, i), 0.0)) * std::abs(slope));
  }

  const Evaluation validation = problem.evaluate(theta, true);
  fit.validation_cost = validation.cost();
  std::tie(fit.rms_z, fit.rms_p) = validation.channel_rms(data);
  fit.rms_ratio = ref.validation_cost > 0.0 ? std::sqrt(fit.validation_cost / ref.validation_cost) : 1.0;
  // Significant: the candidate's own value stands more than `significance` standard errors from what the reference
  // model has (validation is judged by the margin; with tens of thousands of samples a t test of the residuals would
  // find any difference significant, and one of per-segment costs none where only the moves show the effect).
  const double reference_value = nominal_value(ref.model, candidate);
  fit.significance = !fit.fitted ? 0.0
                     : fit.uncertainties.back() > 0.0
                         ? std::abs(fit.values.back() - reference_value) / fit.uncertainties.back()
                         : (fit.values.back() != reference_value ? INFINITY : 0.0);
  fit.counts = fit.fitted && fit.rms_ratio <= 1.0 - options.margin && fit.significance >= options.significance;
  return fit;
}

/// work(i) for i in [0, count) on `threads` threads, in that order.
void in_parallel(size_t count, int threads, const std::function<void(size_t)>& work) {
  std::atomic<size_t> next{0};
  std::vector<std::jthread> workers;
  for (int w = 0; w < std::max(1, threads); ++w)
    workers.emplace_back([&] {
      for (size_t i = next++; i < count; i = next++) work(i);
    });
}

Reference make_reference(const Model& nominal, const ShootingData& data, std::vector<const Candidate*> causes,
                         std::vector<double> values) {
  Reference ref{nominal, std::move(causes), std::move(values), 0.0, {}};
  for (size_t i = 0; i < ref.causes.size(); ++i) field_of(ref.model.conditions, ref.causes[i]->effect) = ref.values[i];
  Evaluation e;
  residuals(ref.model, data, true, e.residuals, e.segment_ends);
  ref.validation_cost = e.cost();
  return ref;
}

std::string describe(const CandidateFit& f) {
  std::ostringstream out;
  out.precision(4);
  out << f.effect << " = " << f.values.back();
  if (!f.excited) out << ": not excited by the recording";
  else if (!f.fitted)
    out << ": screened out (validation RMS z " << f.rms_z * 1e6 << " um, p_rel " << f.rms_p
        << " Pa at its scan's best)";
  else
    out << ": validation RMS z " << f.rms_z * 1e6 << " um, p_rel " << f.rms_p << " Pa (" << f.rms_ratio * 100
        << " % of the reference; " << f.significance << " standard errors from the reference's value)"
        << (f.counts ? " counts" : "");
  return out.str();
}

/// Pearson's correlation of a and b over the samples where both are finite.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k) {
    if (!std::isfinite(a[k]) || !std::isfinite(b[k])) continue;
    n += 1;
    sa += a[k];
    sb += b[k];
    saa += a[k] * a[k];
    sbb += b[k] * b[k];
    sab += a[k] * b[k];
  }
  const double var_a = saa - sa * sa / n, var_b = sbb - sb * sb / n;
  return n < 3 || var_a <= 0 || var_b <= 0 ? 0.0 : (sab - sa * sb / n) / std::sqrt(var_a * var_b);
}

/// A phase of the recording by name, and which samples belong to it.
using Phase = std::pair<const char*, std::function<bool(size_t)>>;

/// Filling and venting by the valve command, holding and moving by the smoothed travel's rate (1 mm/s apart); the
/// predicates refer to `r` and `data`, which must outlive them.
std::vector<Phase> phases_of(const Recording& r, const ShootingData& data) {
  const auto& v = r.v;
  const auto& rate = data.z.rate;
  return {{"filling", [&v](size_t k) { return v[k] > 0.05; }},
          {"venting", [&v](size_t k) { return v[k] < -0.05; }},
          {"holding", [&rate](size_t k) { return std::abs(rate[k]) < 1e-3; }},
          {"moving", [&rate](size_t k) { return std::abs(rate[k]) >= 1e-3; }}};
}

/// A channel the extended model misses by more than floor_multiple floors: by how much, in which phase most, and the
/// signal its residual follows most.
struct Miss {
  const char* channel;
  double rms = 0.0, floor = 0.0, unit = 1.0; ///< m or Pa; unit: the factor to unit_name
  const char* unit_name;
  const char* worst_phase = "";
  double worst_rms = 0.0;
  const char* follows = ""; ///< velocity, travel, pressure or time
  double correlation = 0.0;
};

std::vector<Miss> misses_of(const Recording& r, const ShootingData& data, const Diagnosis& d, double multiple) {
  const std::vector<Phase> phases = phases_of(r, data);
  const auto& rate = data.z.rate;
  const struct {
    const char* name;
    const std::vector<double>& measured;
    const std::vector<double>& predicted;
    double rms, floor, unit;
    const char* unit_name;
    bool z;
  } channels[] = {{"z", r.z, d.extended_prediction.z, d.after.rms_z, d.floor_z, 1e6, "um", true},
                  {"p_rel", r.p_rel, d.extended_prediction.p_rel, d.after.rms_p, d.floor_p, 1.0, "Pa", false}};
  std::vector<Miss> misses;
  for (const auto& c : channels) {
    if (c.rms <= multiple * c.floor) continue;
    Miss m{c.name, c.rms, c.floor, c.unit, c.unit_name};
    std::vector<double> residual(c.measured.size(), NAN);
    for (size_t k = 0; k < residual.size() && k < c.predicted.size(); ++k) residual[k] = c.predicted[k] - c.measured[k];
    m.worst_rms = -1.0;
    for (const auto& [name, include] : phases) {
      const Agreement a = agreement(r, d.extended_prediction, include);
      const double rms = c.z ? a.rms_z : a.rms_p;
      if (a.samples > 0 && rms > m.worst_rms) m.worst_rms = rms, m.worst_phase = name;
    }
    const std::pair<const char*, const std::vector<double>*> signals[] = {
        {"velocity", &rate}, {"travel", &r.z}, {"pressure", &r.p_rel}, {"time", &r.t}};
    for (const auto& [name, signal] : signals)
      if (const double rho = correlation(residual, *signal); std::abs(rho) > std::abs(m.correlation))
        m.correlation = rho, m.follows = name;
    misses.push_back(m);
  }
  return misses;
}

/// Where the extended model's misfit beyond the floor remains, per channel that misses, in words.
std::string where_it_remains(const std::vector<Miss>& misses) {
  std::ostringstream out;
  out.precision(3);
  for (const Miss& m : misses) {
    if (!out.str().empty()) out << "; ";
    out << m.channel << " misses by " << m.rms * m.unit << " " << m.unit_name << " RMS, " << m.rms / m.floor
        << " times its noise floor of " << m.floor * m.unit << " " << m.unit_name << ": most while " << m.worst_phase
        << " (" << m.worst_rms * m.unit << " " << m.unit_name << " RMS), and the residual follows " << m.follows
        << " (correlation " << m.correlation << ")";
  }
  return out.str();
}

/// What the residual following a signal points at: the family of effects to add and what to record to show it.
struct Advice {
  std::string_view follows, family, record;
};
constexpr Advice advice_table[] = {
    {"velocity",
     "a friction or damping law of another form (a breakaway of another shape, creep at the holds, viscous growing "
     "with speed) or a sensor's lag: add a candidate of the friction family (emulator/conditions.hpp)",
     "slow moves (1 to 5 mm/s) and fast ones over the whole travel, with holds of 2 s between them, 60 s or more"},
    {"travel",
     "an effect that changes along the travel (friction or stiffness that depend on z, an error of the maps): add a "
     "candidate with that dependence, or fit the maps again (pta-harness fit-maps)",
     "holds of 2 s at 5 or more travels across the maps' range, 60 s or more"},
    {"pressure",
     "an effect that grows with the pressure (a leak of another law, a flow function of another shape, an error of "
     "the force map): add a candidate of the valve or gas family",
     "pressure steps from low and from high pressure, each followed by a hold of 3 s with the valve closed, 60 s or "
     "more"},
    {"time",
     "a drift (the supply pressure, a leak or the temperature changing during the recording): diagnose the first "
     "and the last third apart and compare their values",
     "the same moves at the start and at the end of a longer recording, 120 s or more"},
};

/// Whether the causes hold friction.
bool friction_named(const Diagnosis& d) {
  return std::any_of(d.causes.begin(), d.causes.end(),
                     [](const Cause& c) { return c.effect == "coulomb_friction" || c.effect == "stribeck_friction"; });
}

/// The signal whose advice fits a channel's miss: what its residual follows where that is clear (|correlation| of
/// 0.3 or more); else, and where friction is already named and z still misses, what its phase points at (moving or
/// holding: friction or a lag; filling or venting: the valve or the gas).
std::string_view advice_key(const Miss& m, const Diagnosis& d) {
  if (std::string_view(m.channel) == "z" && friction_named(d)) return "velocity";
  if (std::abs(m.correlation) >= 0.3) return m.follows;
  const std::string_view phase = m.worst_phase;
  return phase == "filling" || phase == "venting" ? "pressure" : "velocity";
}

/// What to do after an `unexplained` or `ambiguous` verdict: for each channel that misses, the family of effects
/// its residual points at and what to record; for alternatives, the excitation that separates each pair.
std::string next_step_for(const Diagnosis& d, const std::vector<Miss>& misses) {
  std::string out;
  // Stick-slip whose jumps the replay mistimes (docs/diagnosis.md, "Friction and backlash"): 3 jumps or more.
  const bool z_misses =
      std::any_of(misses.begin(), misses.end(), [](const Miss& m) { return std::string_view(m.channel) == "z"; });
  if (z_misses && friction_named(d) && d.breakaways >= 3 && !d.breakaways_cut)
    out = "the travel shows " + std::to_string(d.breakaways) +
          " stick-slip breakaways, whose instants no replay from a segment's start times: diagnose again with "
          "--cut-breakaways (it judges the breakaway force from below only: where the law differs from the "
          "candidate's it can come out high); ";
  if (!misses.empty() && !d.causes.empty()) {
    out += "the causes named (";
    for (size_t i = 0; i < d.causes.size(); ++i) out += (i > 0 ? ", " : "") + d.causes[i].effect;
    out += ") explain part of the misfit; the law of one may differ from its candidate's";
  }
  for (const Miss& m : misses)
    for (const Advice& a : advice_table)
      if (a.follows == advice_key(m, d))
        out += (out.empty() ? "" : "; ") + std::string(m.channel) + " (most while " + m.worst_phase +
               ", the residual following " + m.follows + "): " + std::string(a.family) + "; record " +
               std::string(a.record);
  for (const Alternative& a : d.alternatives)
    out += (out.empty() ? "" : "; ") + std::string("to tell ") + a.replaces + " from " + a.by + ", record " +
           a.separation + ", 30 s or more, and diagnose the two recordings together";
  return out;
}

/// The candidates asked for by name, or every one.
std::vector<const Candidate*> wanted_candidates(const Options& options) {
  std::vector<const Candidate*> wanted;
  if (options.candidates.empty())
    for (const Candidate& c : candidates()) wanted.push_back(&c);
  for (const std::string& name : options.candidates) {
    const Candidate* c = candidate_named(name);
    if (c == nullptr)
      throw DiagnosisError("--candidates: unknown effect '" + name + "' (known: " + candidate_list() + ")");
    wanted.push_back(c);
  }
  return wanted;
}

/// Divides the residuals by the nominal model's misfit per channel (floored), so that travel and pressure weigh alike
/// in every fit.
void scale_by_nominal_misfit(const Model& nominal, ShootingData& data, const Options& options) {
  Evaluation nominal_all, held_out; // prepare_shooting leaves the scales at 1: these residuals are in m and Pa
  residuals(nominal, data, false, nominal_all.residuals, nominal_all.segment_ends);
  residuals(nominal, data, true, held_out.residuals, held_out.segment_ends);
  nominal_all.residuals.insert(nominal_all.residuals.end(), held_out.residuals.begin(), held_out.residuals.end());
  const auto [z, p] = nominal_all.channel_rms(data);
  data.scale_z = std::max(z, options.scale_floor_z);
  data.scale_p = std::max(p, options.scale_floor_p);
}

/// One round from `ref`: every wanted candidate not yet a cause (and whose base is) screened, the most promising
/// fitted in full with the causes, sorted by validation cost; `chosen` is the best that counts, if any.
Round search_round(const Reference& ref, const std::vector<const Candidate*>& wanted, const Recording& recording,
                   const ShootingData& data, const Options& options, int round, const std::string& left_out,
                   const std::function<void(const std::string&)>& progress) {
  Round r;
  r.left_out = left_out;
  for (const Candidate* c : ref.causes) r.reference.emplace_back(c->effect);
  r.reference_cost = ref.validation_cost;
  {
    Evaluation e;
    residuals(ref.model, data, false, e.residuals, e.segment_ends);
    const Criteria c = criteria(e, ref.causes.size());
    r.reference_aic = c.aic;
    r.reference_bic = c.bic;
  }
  std::vector<const Candidate*> tried;
  for (const Candidate* c : wanted) {
    const bool is_cause = std::find(ref.causes.begin(), ref.causes.end(), c) != ref.causes.end();
    const bool base_present =
        c->refines.empty() ||
        std::any_of(ref.causes.begin(), ref.causes.end(), [&](const Candidate* x) { return x->effect == c->refines; });
    if (!is_cause && base_present) tried.push_back(c);
  }
  if (tried.empty()) return r;
  // Every candidate screened, then the most promising fitted in full: more candidates cost scans, not fits.
  const std::string name =
      "round " + std::to_string(round + 1) + (left_out.empty() ? "" : " (without " + left_out + ")");
  progress(name + ": screening " + std::to_string(tried.size()) + " candidates");
  std::vector<Screen> screens(tried.size());
  in_parallel(tried.size(), options.threads,
              [&](size_t i) { screens[i] = screen_candidate(ref, data, *tried[i], options); });
  std::vector<size_t> order(tried.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return screens[a].predicted < screens[b].predicted; });
  std::vector<int> rank(tried.size());
  for (size_t position = 0; position < order.size(); ++position) rank[order[position]] = static_cast<int>(position) + 1;
  progress(name + ": screened; fitting the " +
           std::to_string(std::min<size_t>(tried.size(), static_cast<size_t>(options.full_fits))) + " it ranks first");
  r.fits.resize(tried.size());
  std::mutex report;
  in_parallel(tried.size(), options.threads, [&](size_t position) { // the full fits first
    const size_t i = order[position];
    r.fits[i] = fit_candidate(ref, data, *tried[i], screens[i], rank[i] <= options.full_fits, options);
    r.fits[i].screen_rank = rank[i];
    const std::lock_guard lock(report);
    progress(name + ": " + describe(r.fits[i]));
  });
  for (size_t i = 0; i < tried.size(); ++i)
    if (!r.fits[i].excited && !options.candidates.empty()) {
      std::ostringstream message;
      message << recording.source << ": " << r.fits[i].effect << " is not excited: over its range [" << tried[i]->lower
              << ", " << tried[i]->upper << "]" << (tried[i]->unit.empty() ? "" : " ") << tried[i]->unit
              << " it changes the replay by less than 0.1 %; it needs " << tried[i]->excited_by;
      throw DiagnosisError(message.str());
    }
  std::sort(r.fits.begin(), r.fits.end(),
            [](const CandidateFit& a, const CandidateFit& b) { return a.validation_cost < b.validation_cost; });
  const auto best = std::find_if(r.fits.begin(), r.fits.end(), [](const CandidateFit& f) { return f.counts; });
  if (best == r.fits.end()) return r;
  r.chosen = best->effect;
  return r;
}

/// The fewest causes that fit best. A set's score is its validation cost times `charge` per cause, so that a cause
/// pays for itself only where it lowers the validation RMS by the margin (the rule a forward step's `counts` applies).
/// Forward steps add the candidate that counts best while one does; then each cause is dropped where the others,
/// fitted again without it, score as well, and swapped for the best candidate that counts in its place where that
/// lowers the cost; after a change, forward again. Every round run goes into `rounds`.
struct Search {
  const Model& nominal;
  const std::vector<const Candidate*>& wanted;
  const Recording& recording;
  const ShootingData& data;
  const Options& options;
  const std::function<void(const std::string&)>& progress;
  std::vector<Round>& rounds;
  std::optional<size_t> nominal_round;        ///< the round from the nominal model: the same whenever it is needed
  std::map<std::string, size_t> final_rounds; ///< each cause of the result: the round of the others without it
  double nominal_cost = 0.0;

  [[nodiscard]] double score(const Reference& ref) const {
    const double charge = 1.0 / ((1.0 - options.margin) * (1.0 - options.margin));
    return ref.validation_cost * std::pow(charge, static_cast<double>(ref.causes.size()));
  }

  /// The index in `rounds` of the round from `ref`, every candidate not in it tried.
  size_t round_from(const Reference& ref, const std::string& left_out) {
    if (ref.causes.empty() && nominal_round) return *nominal_round;
    rounds.push_back(
        search_round(ref, wanted, recording, data, options, static_cast<int>(rounds.size()), left_out, progress));
    if (ref.causes.empty()) nominal_round = rounds.size() - 1;
    return rounds.size() - 1;
  }

  [[nodiscard]] Reference with(const CandidateFit& f) const {
    std::vector<const Candidate*> causes;
    for (const std::string& effect : f.effects) causes.push_back(candidate_named(effect));
    Reference ref = make_reference(nominal, data, std::move(causes), f.values);
    ref.uncertainties = f.uncertainties;
    return ref;
  }
  [[nodiscard]] Reference without(const Reference& ref, size_t i) const {
    std::vector<const Candidate*> causes = ref.causes;
    std::vector<double> values = ref.values;
    causes.erase(causes.begin() + static_cast<std::ptrdiff_t>(i));
    values.erase(values.begin() + static_cast<std::ptrdiff_t>(i));
    return make_reference(nominal, data, std::move(causes), std::move(values));
  }
  /// The set's values fitted again together, from where they stand.
  [[nodiscard]] Reference refit(const Reference& ref) const {
    if (ref.causes.empty()) return ref;
    const Reference base = without(ref, ref.causes.size() - 1);
    Screen start;
    start.theta.resize(static_cast<Eigen::Index>(ref.causes.size()));
    for (size_t i = 0; i < ref.causes.size(); ++i)
      start.theta[static_cast<Eigen::Index>(i)] = theta_of(*ref.causes[i], ref.values[i]);
    Evaluation e;
    residuals(ref.model, data, false, e.residuals, e.segment_ends);
    start.rows = e.residuals.size();
    return with(fit_candidate(base, data, *ref.causes.back(), start, true, options));
  }

  /// The best fit of the round that counts, other than `except`; null if none.
  static const CandidateFit* best_counting(const Round& r, std::string_view except) {
    const auto f = std::find_if(r.fits.begin(), r.fits.end(),
                                [&](const CandidateFit& fit) { return fit.counts && fit.effect != except; });
    return f == r.fits.end() ? nullptr : &*f;
  }

  Reference run() {
    Reference ref = make_reference(nominal, data, {}, {});
    nominal_cost = ref.validation_cost;
    // Each change lowers the score; the bound only guards against refits that differ in their last digits.
    for (int pass = 0; pass < 4 * options.max_causes; ++pass) {
      while (static_cast<int>(ref.causes.size()) < options.max_causes) {
        const CandidateFit* added = best_counting(rounds[round_from(ref, "")], "");
        if (added == nullptr || !(added->validation_cost < ref.validation_cost)) break;
        ref = with(*added);
      }
      bool changed = false;
      for (size_t i = 0; i < ref.causes.size() && ref.causes.size() > 1;) {
        Reference rest = refit(without(ref, i));
        if (score(rest) > score(ref)) {
          ++i;
          continue;
        }
        progress("dropped " + std::string(ref.causes[i]->effect) + ": the other causes, fitted again, do as well");
        ref = std::move(rest);
        changed = true;
        i = 0;
      }
      final_rounds.clear();
      for (size_t i = 0; i < ref.causes.size() && !changed; ++i) {
        const std::string cause(ref.causes[i]->effect);
        const size_t index = round_from(without(ref, i), cause);
        final_rounds[cause] = index;
        const CandidateFit* swap = best_counting(rounds[index], cause);
        if (swap == nullptr || !(swap->validation_cost < (1.0 - options.swap_gain) * ref.validation_cost)) continue;
        progress("swapped " + cause + " for " + swap->effect + ": a lower validation cost with as many causes");
        ref = with(*swap);
        changed = true;
      }
      if (!changed) return ref;
    }
    return ref;
  }
};

/// The causes of the final set with their values, and the share of the nominal misfit each explains beyond the others.
void name_causes(Diagnosis& d, const Search& search, const Reference& ref) {
  for (size_t i = 0; i < ref.causes.size(); ++i) {
    const std::string effect(ref.causes[i]->effect);
    const auto round = search.final_rounds.find(effect);
    const double without =
        round == search.final_rounds.end() ? search.nominal_cost : search.rounds[round->second].reference_cost;
    d.causes.push_back({effect, ref.values[i], i < ref.uncertainties.size() ? ref.uncertainties[i] : 0.0,
                        search.nominal_cost > 0.0 ? (without - ref.validation_cost) / search.nominal_cost : 0.0});
  }
}

/// Every set one replacement away from the final one whose replacement counts and whose validation RMS, scaled and
/// per channel, comes within `ambiguity` of the final set's; the first cause that has such sets and its replacements
/// are `ambiguous`.
/// Needs the final set's agreement on the validation segments (d.after) and the noise floors.
void note_alternatives(Diagnosis& d, const Search& search, const Reference& ref, const Options& options) {
  const double window = (1.0 + options.ambiguity) * (1.0 + options.ambiguity); // costs are squares of RMS
  // Near the floor the scaled cost weighs the channel with the larger relative noise most: each channel must come
  // within the window too, or fit to within floor_multiple floors as well, or the data tells the sets apart.
  const auto alike_on = [&](double alternative, double named, double floor) {
    return alternative <= (1.0 + options.ambiguity) * named || alternative <= options.floor_multiple * floor;
  };
  for (const Candidate* cause : ref.causes) {
    const std::string effect(cause->effect);
    const auto round = search.final_rounds.find(effect);
    if (round == search.final_rounds.end()) continue;
    for (const CandidateFit& f : search.rounds[round->second].fits) {
      const bool alike = f.validation_cost <= window * ref.validation_cost &&
                         alike_on(f.rms_z, d.after.rms_z, d.floor_z) && alike_on(f.rms_p, d.after.rms_p, d.floor_p);
      if (!f.counts || f.effect == effect || !alike) continue;
      d.alternatives.push_back(
          {effect, f.effect, f.effects, f.values, f.rms_z, f.rms_p, separation_of(effect, f.effect)});
      if (d.ambiguous.empty() || d.ambiguous.front() == effect) {
        if (d.ambiguous.empty()) d.ambiguous.push_back(effect);
        d.ambiguous.push_back(f.effect);
        d.separation +=
            (d.separation.empty() ? "" : "; ") + effect + " vs " + f.effect + ": " + d.alternatives.back().separation;
      }
    }
  }
}

/// The nominal and the extended model's replays, their agreement on the validation segments and the nominal's by
/// phase, and the evidence of the nominal residuals.
void compare_models(Diagnosis& d, const Model& nominal, const Recording& recording, const ShootingData& data) {
  d.nominal_prediction = predict_all(nominal, data);
  d.extended_prediction = predict_all(d.extended, data);
  std::vector<bool> held_out(recording.size(), false);
  for (const Segment& s : data.segments)
    if (s.validation)
      for (size_t k = s.begin + 1; k <= s.end; ++k) held_out[k] = true;
  const auto on_validation = [&](size_t k) { return held_out[k]; };
  d.before = agreement(recording, d.nominal_prediction, on_validation);
  d.after = agreement(recording, d.extended_prediction, on_validation);
  std::vector<Phase> phases = phases_of(recording, data);
  phases.insert(phases.begin(), {"all", [](size_t) { return true; }});
  for (const auto& [name, include] : phases)
    d.phases.push_back({name, agreement(recording, d.nominal_prediction, include)});
  d.evidence = gather_evidence(nominal, data, d.nominal_prediction);
}

/// Quantities a rig's afternoon changes: the supply, a leak, the gas's temperature, a sensor's zero.
constexpr std::string_view drift_prone[] = {"supply_pressure_offset", "leak_conductance", "temperature_offset",
                                            "pressure_offset", "position_offset"};

/// The segments of the k-th of `parts` spans of equal length of the recording's samples.
ShootingData part_of(const ShootingData& data, size_t k, size_t parts) {
  ShootingData part = data;
  const size_t n = data.recording->size();
  std::erase_if(part.segments, [&](const Segment& s) { return s.begin * parts / n != k; });
  return part;
}

/// After an `unexplained` verdict: each drift-prone candidate fitted on each part of the recording alone, the causes
/// held at their values (a drift-prone cause freed from its). A drift is the candidate whose values move one way from
/// part to part, first and last apart by `significance` standard errors, and whose parts together bring the validation
/// RMS down by the margin from the final set's; the best of them.
std::optional<Drift> find_drift(const ShootingData& data, const Reference& final_set,
                                const std::vector<const Candidate*>& wanted, const Options& options,
                                const std::function<void(const std::string&)>& progress) {
  std::vector<const Candidate*> tried;
  for (const Candidate* c : wanted)
    if (std::find(std::begin(drift_prone), std::end(drift_prone), c->effect) != std::end(drift_prone))
      tried.push_back(c);
  const auto parts = static_cast<size_t>(std::max(2, options.drift_parts));
  std::vector<ShootingData> part_data;
  for (size_t k = 0; k < parts; ++k) part_data.push_back(part_of(data, k, parts));
  std::vector<CandidateFit> fits(tried.size() * parts);
  std::mutex report;
  in_parallel(fits.size(), options.threads, [&](size_t job) {
    const Candidate& candidate = *tried[job / parts];
    const ShootingData& part = part_data[job % parts];
    // The causes held at the whole recording's values: fitted again per part, they took up the drift themselves
    // wherever one is confounded with the candidate, and any candidate then seemed to fit the parts better.
    const Reference base = make_reference(final_set.model, part, {}, {});
    fits[job] = fit_candidate(base, part, candidate, screen_candidate(base, part, candidate, options), true, options);
    const std::lock_guard lock(report);
    progress("drift: part " + std::to_string(job % parts + 1) + " of " + std::to_string(parts) + ": " +
             describe(fits[job]));
  });
  std::optional<Drift> best;
  double best_cost = (1.0 - options.margin) * (1.0 - options.margin) * final_set.validation_cost;
  const Recording& r = *data.recording;
  for (size_t c = 0; c < tried.size(); ++c) {
    Drift drift{std::string(tried[c]->effect), {}, {}, {}, 0.0, 0.0, 0.0};
    double cost = 0.0, z = 0.0, p = 0.0;
    for (size_t k = 0; k < parts; ++k) {
      const CandidateFit& f = fits[c * parts + k];
      drift.values.push_back(f.values.back());
      drift.uncertainties.push_back(f.uncertainties.back());
      drift.times.push_back(r.t[std::min(r.size() - 1, (2 * k + 1) * r.size() / (2 * parts))]);
      cost += f.validation_cost / static_cast<double>(parts);
      z += f.rms_z * f.rms_z / static_cast<double>(parts);
      p += f.rms_p * f.rms_p / static_cast<double>(parts);
    }
    const auto& v = drift.values;
    bool one_way = true;
    for (size_t k = 1; k + 1 < v.size(); ++k) one_way = one_way && (v[k] - v[k - 1]) * (v[k + 1] - v[k]) > 0.0;
    const double apart =
        std::abs(v.back() - v.front()) / std::hypot(drift.uncertainties.front(), drift.uncertainties.back());
    if (!one_way || !(apart >= options.significance) || !(cost < best_cost)) continue;
    drift.rate = (v.back() - v.front()) / (drift.times.back() - drift.times.front());
    drift.rms_z = std::sqrt(z);
    drift.rms_p = std::sqrt(p);
    best_cost = cost;
    best = drift;
  }
  return best;
}

/// "a drift: NAME goes from A to B UNIT across the recording (RATE UNIT/s), ...", for `remains`.
std::string describe_drift(const Drift& drift) {
  std::ostringstream out;
  out.precision(4);
  const std::string_view unit = candidate_named(drift.effect)->unit;
  out << "a drift: " << drift.effect << " goes from " << drift.values.front() << " to " << drift.values.back() << " "
      << unit << " across the recording (" << drift.values.size() << " parts: ";
  for (size_t k = 0; k < drift.values.size(); ++k)
    out << (k > 0 ? ", " : "") << drift.values[k] << " at " << drift.times[k] << " s";
  out << "), " << drift.rate << " " << unit << "/s; fitted per part it brings the validation RMS to z "
      << drift.rms_z * 1e6 << " um, p_rel " << drift.rms_p << " Pa";
  return out.str();
}

/// The verdict against each channel's noise floor (set), and where the misfit remains when the extended model misses.
void conclude(Diagnosis& d, const Recording& recording, const ShootingData& data, const Options& options) {
  const bool fits =
      d.after.rms_z <= options.floor_multiple * d.floor_z && d.after.rms_p <= options.floor_multiple * d.floor_p;
  d.verdict = !fits                 ? Verdict::unexplained
              : d.causes.empty()    ? Verdict::none
              : d.ambiguous.empty() ? Verdict::cause
                                    : Verdict::ambiguous;
  const std::vector<Miss> misses = misses_of(recording, data, d, options.floor_multiple);
  if (!fits) d.remains = where_it_remains(misses);
  if (d.verdict == Verdict::unexplained || d.verdict == Verdict::ambiguous) d.next_step = next_step_for(d, misses);
}

} // namespace

std::string_view to_string(Verdict verdict) {
  switch (verdict) {
  case Verdict::none: return "none";
  case Verdict::cause: return "cause";
  case Verdict::ambiguous: return "ambiguous";
  case Verdict::unexplained: return "unexplained";
  }
  return "?";
}

Diagnosis diagnose(const Model& nominal, const Recording& whole, const Options& options,
                   const std::function<void(const std::string&)>& progress) {
  Diagnosis d;
  d.period = check_recording(whole, *nominal.plant);
  d.gaps = gaps_of(whole, d.period);
  d.blocks = blocks_of(whole, options.longest_replay, options.block_duration);
  if (d.blocks.size() > 1) {
    std::ostringstream line;
    line << whole.source << ": " << whole.t.back() - whole.t.front() << " s recorded; diagnosed on " << d.blocks.size()
         << " blocks of " << options.block_duration << " s spread over it";
    progress(line.str());
  }
  d.diagnosed = samples_of(whole, d.blocks);
  const Recording& recording = d.diagnosed;
  ShootingData data = prepare_shooting(recording, d.period, options.segment_duration, options.cut_breakaways);
  d.breakaways = data.breakaways.size();
  d.breakaways_cut = options.cut_breakaways;
  if (data.segments.size() < 3)
    throw RecordingError(recording.source + ": too short for three segments of " +
                         common::exact_text(options.segment_duration) + " s");
  const std::vector<const Candidate*> wanted = wanted_candidates(options);
  scale_by_nominal_misfit(nominal, data, options);
  d.scale_z = data.scale_z;
  d.scale_p = data.scale_p;

  Search search{nominal, wanted, recording, data, options, progress, d.rounds, {}, {}, 0.0};
  const Reference ref = search.run();
  d.floor_z = std::max(noise_floor(recording.z), 1e-6 / std::sqrt(12.0));    // at least the wire's 1 um step
  d.floor_p = std::max(noise_floor(recording.p_rel), 1.0 / std::sqrt(12.0)); // and its 1 Pa step
  name_causes(d, search, ref);
  d.extended = ref.model;
  compare_models(d, nominal, recording, data);
  note_alternatives(d, search, ref, options);
  conclude(d, recording, data, options);
  if (d.verdict == Verdict::unexplained) {
    d.drift = find_drift(data, ref, wanted, options, progress);
    if (d.drift) {
      d.remains += "; " + describe_drift(*d.drift);
      d.next_step = "find what changes " + d.drift->effect +
                    " during the recording (the supply's regulator, a fitting or the gas warming up) and hold it, or "
                    "diagnose recordings short enough for it to stay; " +
                    d.next_step;
    }
  }
  return d;
}

} // namespace pta::diagnose
