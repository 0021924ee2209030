// The spectra and traces of the chosen designs: re-evaluated with their tables
// from the model study a design study varies, or read from the table CSVs that
// `railopt run --out` wrote beside the result document.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/study_folder.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner::report {

// The model study (f->model_path); nullopt, with a warning, when it cannot be
// loaded.
std::optional<ModelStudy> LoadBaseModel(StudyFolder* f);
// The units of the design variables, from the resolved model's schema.
void FillUnits(StudyFolder* f, const std::optional<ModelStudy>& model);
// Evaluates the chosen design with record_tables; warns when a metric differs
// from the recorded one (the model or its data files changed since the run).
void Reevaluate(StudyFolder* f, const ModelStudy& model, Chosen* chosen);

// A table CSV written by `--out` (runner/study/output.cc: header row of column names).
std::optional<Table> ReadTableCsv(const std::filesystem::path& path, const std::string& name);
// DIR/<design>-psd.csv, -third_octave.csv, -trace.csv, where present.
void TablesFromFiles(const StudyFolder& f, Chosen* chosen);

const Table* FindTable(const Evaluation& e, const std::string& name);
const std::vector<double>* Column(const Table& t, const std::string& name);

}  // namespace railopt::runner::report
