#pragma once
// The transfer and sky-basis options of a study (dl::StudySettings), shared by `daylight study` and
// `daylight annual` so that each option has one spelling, one default and one range in every program:
//   --bands --rays --bounce-rays --bounces --max-edge --sun-disc-samples --sun-bounce-rays --sky-basis
//   --sky-patches --sky-patch-depth --sky-patch-rays --bounce-sky-patches --sh-error-target --threads --seed

#include <string>

#include <CLI/CLI.hpp>

#include "daylight/pipeline/study.hpp"

namespace apps {

/// Adds the options bound to `settings` (defaults shown from its current values) and --sky-basis bound to
/// `sky_basis` (auto, sh, patches; resolve with dl::parse_sky_basis_mode before validating).
void add_study_settings_options(CLI::App& app, dl::StudySettings& settings, std::string& sky_basis);

}  // namespace apps
