#include "diagnose/recording.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace pta::diagnose {
namespace {

[[noreturn]] void refuse(const Recording& r, size_t row, const std::string& rule) {
  std::string where = r.source + ": sample " + std::to_string(row + 1);
  if (row < r.t.size() && std::isfinite(r.t[row])) {
    char t[32];
    where += " (t = " + std::string(t, std::to_chars(t, t + sizeof t, r.t[row]).ptr) + " s)";
  }
  throw RecordingError(where + ": " + rule);
}

} // namespace

double median_step(const std::vector<double>& times) {
  std::vector<double> steps;
  for (size_t k = 1; k < times.size(); ++k) steps.push_back(times[k] - times[k - 1]);
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

double noise_floor(const std::vector<double>& values) {
  if (values.size() < 8) return 0.0;
  std::vector<double> third(values.size() - 3);
  for (size_t k = 0; k + 3 < values.size(); ++k)
    third[k] = values[k + 3] - 3.0 * values[k + 2] + 3.0 * values[k + 1] - values[k];
  const auto middle = third.begin() + static_cast<std::ptrdiff_t>(third.size() / 2);
  std::nth_element(third.begin(), middle, third.end());
  const double median = *middle;
  for (double& d : third) d = std::abs(d - median);
  std::nth_element(third.begin(), middle, third.end());
  return 1.4826 * *middle / std::sqrt(20.0);
}

double fastest_pressure_rate(const model::Plant& plant) {
  // The valve's largest mass flow, choked, into or out of the smallest volume of the maps' range, at the
  // plant's polytropic exponent; the volume change of a move adds less than this at any feasible speed.
  const model::Gas& gas = plant.gas();
  const model::Valve& valve = plant.valve();
  const model::MapRange& range = plant.map_range();
  const double flow = gas.ambient_density * std::max(valve.conductance.max() * valve.supply_pressure,
                                                     -valve.conductance.min() * (range.p_max + gas.ambient_pressure));
  double smallest = INFINITY;
  constexpr int steps = 16;
  for (int i = 0; i <= steps; ++i)
    for (int j = 0; j <= steps; ++j)
      smallest = std::min(smallest, plant.maps()
                                        .evaluate(range.z_min + (range.z_max - range.z_min) * i / steps,
                                                  range.p_min + (range.p_max - range.p_min) * j / steps)
                                        .volume.value);
  return gas.polytropic_exponent * flow * gas.gas_constant * gas.temperature / smallest;
}

std::vector<Gap> gaps_of(const Recording& r, double period) {
  std::vector<Gap> gaps;
  for (size_t k = 1; k < r.size(); ++k)
    if (const double step = r.t[k] - r.t[k - 1]; step > 1.5 * period)
      gaps.push_back({k, r.t[k - 1], step, static_cast<size_t>(std::lround(step / period) - 1)});
  return gaps;
}

std::vector<Block> blocks_of(const Recording& r, double longest, double length) {
  const double first = r.t.front(), span = r.t.back() - first;
  const auto block_at = [&](double start, double end) {
    const auto begin = static_cast<size_t>(std::lower_bound(r.t.begin(), r.t.end(), start) - r.t.begin());
    const auto past = static_cast<size_t>(std::upper_bound(r.t.begin(), r.t.end(), end) - r.t.begin());
    return Block{begin, past, r.t[begin], r.t[past - 1] - r.t[begin]};
  };
  if (span <= longest) return {block_at(first, r.t.back())};
  const auto count = std::max<size_t>(2, static_cast<size_t>(longest / length));
  const double spacing = (span - length) / static_cast<double>(count - 1);
  std::vector<Block> blocks;
  for (size_t i = 0; i < count; ++i) {
    const double start = first + spacing * static_cast<double>(i);
    blocks.push_back(block_at(start, start + length));
  }
  return blocks;
}

Recording samples_of(const Recording& r, const std::vector<Block>& blocks) {
  Recording out{r.source, {}, {}, {}, {}};
  for (const Block& b : blocks)
    for (auto [from, to] : {std::pair{&r.t, &out.t}, {&r.v, &out.v}, {&r.z, &out.z}, {&r.p_rel, &out.p_rel}})
      to->insert(to->end(), from->begin() + static_cast<std::ptrdiff_t>(b.begin),
                 from->begin() + static_cast<std::ptrdiff_t>(b.end));
  return out;
}

double check_recording(const Recording& r, const model::Plant& plant) {
  const size_t n = r.size();
  if (r.v.size() != n || r.z.size() != n || r.p_rel.size() != n)
    throw RecordingError(r.source + ": the columns t, v, z, p_rel differ in length");
  if (n < 3) throw RecordingError(r.source + ": " + std::to_string(n) + " samples; at least 2 s are needed");
  const struct {
    const std::vector<double>& values;
    const char* name;
  } columns[] = {{r.t, "t"}, {r.v, "v"}, {r.z, "z"}, {r.p_rel, "p_rel"}};
  for (const auto& column : columns)
    for (size_t k = 0; k < n; ++k)
      if (!std::isfinite(column.values[k])) refuse(r, k, std::string(column.name) + " is not a finite number");
  for (size_t k = 0; k < n; ++k)
    if (std::abs(r.v[k]) > 1.0) refuse(r, k, "v is outside [-1, 1]");
  for (size_t k = 1; k < n; ++k)
    if (!(r.t[k] > r.t[k - 1])) refuse(r, k, "t does not increase");
  const double period = median_step(r.t);
  if (period < shortest_period || period > longest_period) {
    std::ostringstream rule;
    rule << "the time column's period is " << period << " s, not plausibly seconds (a sensor period lies in ["
         << shortest_period << ", " << longest_period << "] s; milliseconds?)";
    refuse(r, 1, rule.str());
  }
  const auto step_rule = [&](size_t k) {
    std::ostringstream rule;
    rule.precision(6);
    rule << "a step of " << r.t[k] - r.t[k - 1] << " s where the recording's period is " << period << " s: ";
    return rule.str();
  };
  for (size_t k = 1; k < n; ++k)
    if (const double periods = (r.t[k] - r.t[k - 1]) / period;
        periods < 0.5 || (periods > 1.5 && std::abs(periods - std::round(periods)) > 0.25))
      refuse(r, k, step_rule(k) + "time is irregular (not a whole number of periods)");
  size_t missing = 0;
  for (const Gap& gap : gaps_of(r, period)) {
    if (gap.missing > longest_gap)
      refuse(r, gap.before,
             step_rule(gap.before) + std::to_string(gap.missing) + " samples are missing, a gap longer than the " +
                 std::to_string(longest_gap) + " periods a recording may drop at once");
    missing += gap.missing;
  }
  if (static_cast<double>(missing) > most_missing * static_cast<double>(n + missing)) {
    std::ostringstream rule;
    rule << r.source << ": " << missing << " of " << n + missing << " samples are missing in gaps, more than the "
         << 100 * most_missing << " % a recording may drop";
    throw RecordingError(rule.str());
  }
  if (r.t.back() - r.t.front() < shortest_recording) {
    std::ostringstream rule;
    rule << r.source << ": " << r.t.back() - r.t.front() << " s recorded; the analysis needs at least "
         << shortest_recording << " s";
    throw RecordingError(rule.str());
  }
  // Nothing moved: no cause can be told from another (every candidate "explains" 0 %), so there is nothing to
  // diagnose. One step of the wire is the least change (1 um, 1 Pa, a valve step of 1/32767).
  const auto spread = [](const std::vector<double>& values) {
    const auto [low, high] = std::minmax_element(values.begin(), values.end());
    return *high - *low;
  };
  if (spread(r.z) < 1e-6 && spread(r.p_rel) < 1.0 && spread(r.v) < 1.0 / 32767.0) {
    std::ostringstream rule;
    rule << r.source << ": no excitation: z, p_rel and v stay within one step of the wire (spread " << spread(r.z)
         << " m, " << spread(r.p_rel) << " Pa, " << spread(r.v)
         << "): no cause can be told apart; record moves or a valve profile";
    throw RecordingError(rule.str());
  }
  // Values and steps no plant of this kind can have: a spike of the sensor or of the file, whatever the maps say.
  const model::MapRange& range = plant.map_range();
  const double pressure_step = spike_margin * fastest_pressure_rate(plant) * period + 10.0 * noise_floor(r.p_rel);
  const double ambient = plant.gas().ambient_pressure;
  const double supply = plant.valve().supply_pressure - ambient;
  const double travel_span = range.z_max - range.z_min;
  for (size_t k = 0; k < n; ++k) {
    std::ostringstream rule;
    rule.precision(6);
    if (r.p_rel[k] < -ambient) {
      rule << "p_rel = " << r.p_rel[k] << " Pa lies below vacuum (" << -ambient << " Pa)";
    } else if (r.p_rel[k] > 1.1 * supply + 1e4) {
      rule << "p_rel = " << r.p_rel[k] << " Pa lies above what the supply (" << supply
           << " Pa relative) can give a chamber, with its margin (10 % + 10 kPa)";
    } else if (r.z[k] < range.z_min - travel_span || r.z[k] > range.z_max + travel_span) {
      rule << "z = " << r.z[k] << " m lies further outside the maps' travel [" << range.z_min << ", " << range.z_max
           << "] m than the maps span";
    } else if (k > 0 && std::abs(r.z[k] - r.z[k - 1]) > fastest_travel * std::max(period, r.t[k] - r.t[k - 1])) {
      const double dt = std::max(period, r.t[k] - r.t[k - 1]);
      rule << "z jumps by " << r.z[k] - r.z[k - 1] << " m in " << (dt > 1.5 * period ? "a gap" : "one period") << ": "
           << std::abs(r.z[k] - r.z[k - 1]) / dt << " m/s, beyond the " << fastest_travel
           << " m/s no PTA moves its load at (a spike)";
    } else if (k > 0 && std::abs(r.p_rel[k] - r.p_rel[k - 1]) >
                            pressure_step * std::max(1.0, std::round((r.t[k] - r.t[k - 1]) / period))) {
      rule << "p_rel jumps by " << r.p_rel[k] - r.p_rel[k - 1] << " Pa in one period, beyond the " << pressure_step
           << " Pa that " << spike_margin << " times the fastest fill or vent of the plant's valve and chamber ("
           << fastest_pressure_rate(plant) << " Pa/s) and 10 noise floors allow (a spike)";
    } else {
      continue;
    }
    refuse(r, k, rule.str());
  }
  const auto [v_low, v_high] = std::minmax_element(r.v.begin(), r.v.end());
  const auto [z_low, z_high] = std::minmax_element(r.z.begin(), r.z.end());
  if (*v_low == *v_high && *z_high - *z_low > travel_without_valve) {
    std::ostringstream rule;
    rule << "the valve command is " << *v_low << " in every sample while z moves by " << (*z_high - *z_low) * 1e3
         << " mm: the valve command is missing (a candump log without ValveCommand frames, a wrong column)";
    refuse(r, static_cast<size_t>(z_high - r.z.begin()), rule.str());
  }
  // The maps are fitted over a range; a model replayed outside it extrapolates polynomials and says nothing.
  size_t outside = 0, first_outside = n;
  for (size_t k = 0; k < n; ++k)
    if (r.z[k] < range.z_min || r.z[k] > range.z_max || r.p_rel[k] < range.p_min || r.p_rel[k] > range.p_max) {
      ++outside;
      first_outside = std::min(first_outside, k);
    }
  if (outside > n / 100) {
    std::ostringstream rule;
    rule.precision(6);
    rule << outside << " of " << n << " samples lie outside the plant's maps (z in [" << range.z_min << ", "
         << range.z_max << "] m, p_rel in [" << range.p_min << ", " << range.p_max
         << "] Pa); this one is the first: the plant file has no maps for the recorded range";
    refuse(r, first_outside, rule.str());
  }
  return period;
}

} // namespace pta::diagnose
