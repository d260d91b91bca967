#pragma once
// Rest-to-rest reference moves of eq (25): y_d = y0 + (y1 - y0) sum_{i=4..7} p_i (t/T)^i with p4..p7 = 35, -84, 70,
// -20, three times continuously differentiable, derivatives analytic.

#include <array>
#include <cstddef>
#include <vector>

namespace pta::controller {

/// y_d and its first three derivatives: m, m/s, m/s^2, m/s^3.
struct Reference {
  double y = 0.0, y_dot = 0.0, y_ddot = 0.0, y_dddot = 0.0;
  /// [y, y', y''], the flat coordinates x* of eq (14).
  [[nodiscard]] std::array<double, 3> flat() const { return {y, y_dot, y_ddot}; }
  bool operator==(const Reference&) const = default;
};

/// One move from its start position to `target` (m) over `duration` T (s), starting at `start_time` (s).
struct Move {
  double start_time = 0.0;
  double target = 0.0;
  double duration = 1.0;
  int id = 0;
};

/// The eq (25) polynomial for one move.
[[nodiscard]] Reference move_reference(double from, double to, double duration, double time_into_move);

/// A sequence of moves with rests between them; at rest the reference holds the last target.
class MotionPlan {
public:
  explicit MotionPlan(double initial_position) : initial_position_(initial_position) {}
  /// Appends a move; throws std::invalid_argument when it starts before the previous one ended or T <= 0.
  void add(const Move& move);
  [[nodiscard]] Reference at(double t) const;
  /// The move running at t (or the last one begun), nullptr before the first move.
  [[nodiscard]] const Move* move_at(double t) const;
  /// Where the move with index k starts (m).
  [[nodiscard]] double start_position(std::size_t k) const;
  [[nodiscard]] const std::vector<Move>& moves() const { return moves_; }
  [[nodiscard]] double end_time() const;

private:
  double initial_position_;
  std::vector<Move> moves_;
};

} // namespace pta::controller
