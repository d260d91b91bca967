#pragma once
// The controller file (YAML, SI units): the controller's plant model, gains, anti-windup, limits, control period.
// Fields are documented in docs/controller-file.md.

#include "controller/settings.hpp"
#include "model/file/strict_yaml.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace pta::file {

struct ControllerFile {
  controller::ControllerSettings settings;
  std::string model_path; ///< plant file of the controller's model, resolved against the controller file's folder
  /// What the loaders log: each effect of the model's plant file that `compensate: all` leaves alone.
  std::vector<std::string> warnings;
};

/// Reads and checks a controller file; throws FileError naming the file, the field and the rule.
[[nodiscard]] ControllerFile load_controller(const std::string& path);
/// The same from text; `name` stands for the file in messages, relative model paths resolve against `folder`.
[[nodiscard]] ControllerFile parse_controller(const std::string& text, const std::string& name,
                                              const std::string& folder);

/// Whether the controller can compensate the effect of that name (docs/compensation.md).
[[nodiscard]] bool is_compensable(std::string_view effect);

/// A controller file's text for these settings, every number exact, its model at `model` (as the file will name it:
/// relative to its folder, or absolute) and compensating the effects `compensate` names; a comment line first.
[[nodiscard]] std::string controller_text(const controller::ControllerSettings& settings, const std::string& model,
                                          const std::vector<std::string>& compensate, const std::string& comment);

} // namespace pta::file
