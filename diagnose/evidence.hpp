#pragma once
// Residuals located in the sub-models: the equation errors of the mechanics (eq 2) and of the pneumatics (eq 7 with
// eq 9) from smoothed measurements, their correlation with each candidate's signature, and the whiteness of the
// replay's residual.

#include "diagnose/shooting.hpp"

#include <string>
#include <vector>

namespace pta::diagnose {

/// One signature: a signal a candidate's error would follow, and how much each equation error follows it.
struct SignatureCorrelation {
  std::string signature;   ///< e.g. "sign of velocity"
  std::string suggests;    ///< the candidates it points to
  double mechanical = 0.0; ///< Pearson correlation with the mechanical equation error
  double pneumatic = 0.0;  ///< with the pneumatic one
};

struct Evidence {
  size_t first_sample = 0;              ///< the recording's sample of the errors' first entry (the ends are left out)
  std::vector<double> velocity;         ///< m/s per sample, smoothed: what friction's error follows
  std::vector<double> mechanical_error; ///< N per sample: m z'' - (F - k z - d z' + m g)
  std::vector<double> pneumatic_error;  ///< Pa/s per sample: p' - model p'
  double mechanical_rms = 0.0;          ///< N
  double pneumatic_rms = 0.0;           ///< Pa/s
  std::vector<SignatureCorrelation> correlations;
  /// Fraction of the replay residual's autocorrelations at lags 1..50 outside the 99 % band +-2.58/sqrt(N)
  /// (docs/background.md section 4): 0.01 for white residuals.
  double whiteness_z = 0.0, whiteness_p = 0.0;
};

/// The evidence for `model` against the recording; the prediction is the model's replay (predict_all).
[[nodiscard]] Evidence gather_evidence(const Model& model, const ShootingData& data, const Prediction& prediction);

} // namespace pta::diagnose
