#include "controller/trajectory.hpp"

#include <algorithm>
#include <stdexcept>

namespace pta::controller {

Reference move_reference(double from, double to, double duration, double time_into_move) {
  if (time_into_move <= 0.0) return {from, 0.0, 0.0, 0.0};
  if (time_into_move >= duration) return {to, 0.0, 0.0, 0.0};
  const double s = time_into_move / duration;
  const double s2 = s * s, s3 = s2 * s;
  // sum p_i s^i and its s-derivatives, p4..p7 = 35, -84, 70, -20 (Horner in s).
  const double shape = s3 * s * (35.0 + s * (-84.0 + s * (70.0 - 20.0 * s)));
  const double shape_1 = s3 * (140.0 + s * (-420.0 + s * (420.0 - 140.0 * s)));
  const double shape_2 = s2 * (420.0 + s * (-1680.0 + s * (2100.0 - 840.0 * s)));
  const double shape_3 = s * (840.0 + s * (-5040.0 + s * (8400.0 - 4200.0 * s)));
  const double span = to - from;
  return {from + span * shape, span * shape_1 / duration, span * shape_2 / (duration * duration),
          span * shape_3 / (duration * duration * duration)};
}

void MotionPlan::add(const Move& move) {
  if (!(move.duration > 0.0)) throw std::invalid_argument("move duration must be positive");
  if (!moves_.empty() && move.start_time < moves_.back().start_time + moves_.back().duration)
    throw std::invalid_argument("a move must start after the previous one has ended");
  moves_.push_back(move);
}

const Move* MotionPlan::move_at(double t) const {
  const auto after =
      std::upper_bound(moves_.begin(), moves_.end(), t, [](double time, const Move& m) { return time < m.start_time; });
  return after == moves_.begin() ? nullptr : &*(after - 1);
}

double MotionPlan::start_position(size_t k) const { return k == 0 ? initial_position_ : moves_[k - 1].target; }

Reference MotionPlan::at(double t) const {
  const Move* move = move_at(t);
  if (move == nullptr) return {initial_position_, 0.0, 0.0, 0.0};
  const auto k = static_cast<size_t>(move - moves_.data());
  return move_reference(start_position(k), move->target, move->duration, t - move->start_time);
}

double MotionPlan::end_time() const { return moves_.empty() ? 0.0 : moves_.back().start_time + moves_.back().duration; }

} // namespace pta::controller
