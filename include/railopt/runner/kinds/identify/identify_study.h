// Study kind "identify": fits parameters of a model to measured output PSDs of
// one or more ride-test runs with Ceres (include/railopt/identify/identify.h). The model is the
// one the model study names (runner/model_registry.h); it must offer output
// spectra (Model::spectral(), model/spectral.h), e.g. "vehicle". The study-file
// shape is in docs/identification.md:
//
//   [study]
//   kind = "identify"
//   model = "vehicle.toml"            # a model study, relative to this file
//   [[data]]
//   file = "ride-test-80mph.csv"      # measured PSDs (signal/measured_psd.h)
//   set = { "operation.speed_mph" = 80.0 }
//   channels = { front_accel_g = "front_accel_g" }   # data column -> model output
//   averages = 20
//   [[parameters]]
//   key = "vehicle.conicity"
//   lower = 0.01
//   upper = 0.3
//   initial = 0.05
//   [fit]
//   band_hz = [0.3, 10.0]
//   cost = "log-spectral"             # or "whittle"
//
// Result: one case "fit" (model: the model's name) whose inputs are the fitted
// values and whose metrics hold K.std_error, K.ci_lower and K.ci_upper (the
// interval at fit.confidence_level, 0.95 by default) for every key K, then
// final_cost, initial_cost, iterations, model_evaluations, residuals,
// reduced_chi_square, condition_number and corr.K1.K2 for every pair; its tables
// fit_<run>_<channel> hold frequency_hz, measured, fitted, measured_lower,
// measured_upper (the chi-square band of the measurement at the same level) and
// residual (the standardized residual of the cost).
#pragma once

#include <string>

#include <railopt/runner/study/run.h>

namespace railopt::runner {

// Throws UserError naming the file, line and key for a bad study file (a model
// without output spectra: key study.model), and the file, line and column for
// bad data, before the fit starts.
StudyResult RunIdentify(const std::string& path, const RunOptions& options);

// All of RunIdentify's checks of the study file and its data, without the fit
// (the identify kind's Parse defers them to Run; the study-file fuzz target
// calls this to read the whole file without running anything).
void CheckIdentifyStudy(const std::string& path, const RunOptions& options);

}  // namespace railopt::runner
