#pragma once
// Diagnosis of a recording: replay on the nominal model, fit every candidate effect by output error on the
// estimation segments, judge each on the held-out validation segments, and search for the fewest causes that fit
// best: forward steps while a further cause clears the margin, then each cause dropped or swapped for another
// candidate while that lowers the score (validation cost, charged per cause). docs/diagnosis.md says how it decides.

#include "diagnose/evidence.hpp"
#include "diagnose/shooting.hpp"

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pta::diagnose {

struct Options {
  std::vector<std::string> candidates; ///< names (candidates()); empty: all
  double segment_duration = 0.3;       ///< s of each multiple-shooting segment
  /// No segment spans a stick-slip breakaway the measured travel shows (prepare_shooting): for a rig whose friction
  /// has a breakaway above its Coulomb level.
  bool cut_breakaways = false;
  /// A cause counts only when it brings the validation RMS (both channels, each divided by the nominal misfit)
  /// down by this fraction of the reference model's, and significantly (see `significance`).
  double margin = 0.2;
  double significance = 3.0; ///< standard errors between the fitted value and the reference model's
  int max_causes = 4;
  /// A swap of one cause for another candidate is taken only when it lowers the validation cost by this fraction:
  /// refits from other starting values differ in the last digits, and the search must not go round in circles.
  double swap_gain = 0.01;
  int threads = 2;
  /// The extended model fits when its validation RMS is at most this many times each channel's noise floor
  /// (noise_floor): a perfect model's replay misses by 1-2 floors (the segments start from noisy states).
  double floor_multiple = 3.0;
  /// Values of each candidate's coarse scan over its range before any fit: several effects (dead band, delay, a time
  /// constant) have more than one dip, and the scan's best is where the fit starts.
  int scan_points = 9;
  /// Candidates fitted in full each round, those whose screen (the scan's best and one Gauss-Newton step from it)
  /// predicts the lowest cost; the rest are screened out. A round of every candidate fitted in full cost 23 fits;
  /// the cause of the round was the screen's first or second in every test.
  int full_fits = 6;
  /// Parts an `unexplained` recording is cut into to look for a drift (Drift), in time order.
  int drift_parts = 3;
  /// A set with one cause replaced by another candidate that counts in its place, whose validation RMS comes within
  /// this fraction of the named set's, makes the diagnosis ambiguous: the data cannot tell them apart.
  double ambiguity = 0.2;
  /// m, Pa: the least each channel's residuals are divided by (the nominal model's misfit otherwise), about the wire's
  /// quantisation (1 um / sqrt(12) = 2.9e-7 m; 0.6 Pa, twice 1 Pa / sqrt(12)): a recording the nominal model fits
  /// to its noise does not have that noise weighed as if it were misfit.
  double scale_floor_z = 3e-7, scale_floor_p = 0.6;
  /// s: a recording longer than this is diagnosed on blocks of `block_duration` spread over it, this long in all
  /// (blocks_of); 8 blocks of 30 s hold 800 segments, ten times what a cause needs to stand out.
  double longest_replay = 240.0, block_duration = 30.0;
};

/// One candidate fitted in one round: its parameters are the earlier causes' and its own, all fitted again.
struct CandidateFit {
  std::string effect;                ///< the candidate this round adds
  std::vector<std::string> effects;  ///< every fitted parameter: the earlier causes, then the candidate
  std::vector<double> values;        ///< in each effect's unit
  std::vector<double> uncertainties; ///< standard errors, robust to correlated residuals within a segment
  bool excited = true;               ///< the recording moves the replay when the value moves over its range
  bool fitted = true;                ///< fitted in full; false: screened out, at its scan's best, never counting
  int screen_rank = 0;               ///< 1: the screen predicted it the lowest cost of the round
  double estimation_cost = 0.0;      ///< mean square of the scaled residuals on the estimation segments
  double validation_cost = 0.0;      ///< the same on the validation segments
  double aic = 0.0, bic = 0.0;       ///< on the estimation segments (docs/background.md section 4)
  double rms_z = 0.0, rms_p = 0.0;   ///< m, Pa: validation
  double rms_ratio = 1.0;            ///< sqrt(validation cost / the reference model's)
  double significance = 0.0;         ///< |value - the reference model's value| / uncertainty
  bool counts = false;               ///< clears margin and significance
};

/// One step of the search: the model it starts from, every candidate tried (best validation first).
struct Round {
  std::string left_out;               ///< empty: a forward step; else the cause left out, every candidate in its place
  std::vector<std::string> reference; ///< causes already in the model
  double reference_cost = 0.0;        ///< its validation cost
  double reference_aic = 0.0, reference_bic = 0.0;
  std::vector<CandidateFit> fits;
  std::string chosen; ///< empty: no candidate counts
};

struct Cause {
  std::string effect;
  double value = 0.0, uncertainty = 0.0; ///< the effect's unit
  /// Of the nominal model's misfit (validation cost, both channels scaled) it explains beyond the other causes: the
  /// cost of the final set without it (the others' values held) less the set's.
  double share = 0.0;
};

/// A set of causes that fits about as well as the one named (one cause replaced by another candidate).
struct Alternative {
  std::string replaces, by;         ///< the cause of the named set, the candidate in its place
  std::vector<std::string> effects; ///< the whole set
  std::vector<double> values;       ///< in each effect's unit
  double rms_z = 0.0, rms_p = 0.0;  ///< m, Pa: validation
  std::string separation;           ///< the excitation that tells `replaces` from `by`
};

/// A quantity that changes during the recording: fitted on each part of it alone (the causes held at their values),
/// its value moves one way from part to part, and the parts' values together fit better than any one value does.
struct Drift {
  std::string effect;
  std::vector<double> values, uncertainties; ///< per part, in the effect's unit
  std::vector<double> times;                 ///< s: each part's middle
  double rate = 0.0;                         ///< the effect's unit per s, from the first part to the last
  double rms_z = 0.0, rms_p = 0.0;           ///< m, Pa: validation, each part at its own value
};

struct PhaseAgreement {
  std::string phase; ///< all, filling, venting, holding, moving
  Agreement agreement;
};

/// none: the nominal model fits to the noise floor; cause or ambiguous: the extended model does (ambiguous: another
/// candidate explains about as much); unexplained: even the extended model misses by more than floor_multiple floors
/// (what it found is still listed, with its share).
enum class Verdict { none, cause, ambiguous, unexplained };
/// Its name in diagnosis.json and on the command line.
[[nodiscard]] std::string_view to_string(Verdict verdict);

struct Diagnosis {
  Verdict verdict = Verdict::none;
  double floor_z = 0.0, floor_p = 0.0; ///< m, Pa: each channel's noise, estimated from the recording
  std::string remains;        ///< unexplained: where the misfit remains (phase, what it follows), and a drift found
  std::optional<Drift> drift; ///< unexplained: the quantity that changes during the recording, if one explains more
  std::string next_step;      ///< unexplained or ambiguous: the family of effects to add, what to record and how long
  std::vector<Cause> causes;  ///< in the order found
  std::vector<std::string> ambiguous;    ///< the first cause with alternatives and the candidates that can replace it
  std::string separation;                ///< the excitation that would tell them apart
  std::vector<Alternative> alternatives; ///< every set one replacement away that fits about as well
  std::vector<Round> rounds;
  Agreement before, after;            ///< validation segments: nominal and extended model
  std::vector<PhaseAgreement> phases; ///< the nominal replay over all segments, by phase
  Model extended;
  Prediction nominal_prediction, extended_prediction;
  Evidence evidence;                   ///< of the nominal model
  double scale_z = 0.0, scale_p = 0.0; ///< m, Pa: the nominal misfit the residuals are divided by
  double period = 0.0;                 ///< s
  std::vector<Gap> gaps;               ///< of the recording: no segment spans one
  size_t breakaways = 0;               ///< stick-slip breakaways the measured travel shows (prepare_shooting)
  bool breakaways_cut = false;         ///< and whether they were cut out of the segments (Options::cut_breakaways)
  std::vector<Block> blocks;           ///< of the recording, diagnosed; one block: all of it
  Recording diagnosed;                 ///< the blocks' samples: what the predictions and the evidence are of
};

/// A candidate asked for by name that the recording does not excite, or an unknown name.
class DiagnosisError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Diagnoses the recording against `nominal` (plant and conditions: a plant file's effects are part of the nominal
/// model); a long one on its blocks (Options::longest_replay). `progress` gets a line per screen and per fitted
/// candidate, from several threads one at a time.
[[nodiscard]] Diagnosis diagnose(const Model& nominal, const Recording& recording, const Options& options,
                                 const std::function<void(const std::string&)>& progress);

} // namespace pta::diagnose
