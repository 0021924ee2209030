// Study kinds: what `[study] kind = "..."` names. A kind is a type that reads
// its study file into a spec (Parse) and runs the spec (Run); each kind
// registers itself in its own folder (runner/kinds/<kind>/, RAILOPT_REGISTER_STUDY_KIND). The
// runner, the outputs and the report ask the kind, never compare its name.
//
// Parse checks all of a study file before anything runs: every bad key, value
// or reference is a UserError naming the file, line and key. The report parses
// the study text recorded in a study folder with the same Parse, so the study
// file has exactly one reader.
//
// Thread safety: kinds are immutable singletons; Parse and Run may be called
// from any thread (Run uses options.threads worker threads of its own).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <railopt/runner/study/run.h>

namespace railopt::runner {

struct DesignStudy;
class StudyKind;
namespace report {
class KindReport;
}

// A study file as read: where it was and the text it held. A spec keeps the
// text it was parsed from, so that a recorded study is hashed and stored as
// read, whatever happens to the file afterwards.
struct StudySource {
  std::string path;
  std::string text;
};
// Reads a study file (UserError "file not found" when it cannot be read).
StudySource ReadStudySource(const std::string& path);
// The kind a study source names in [study] kind ("evaluate" when absent).
std::string StudyKindName(const StudySource& source);

// A parsed study file. Each kind derives its own spec.
struct StudySpec {
  virtual ~StudySpec() = default;
  const StudyKind* kind = nullptr;
  StudySource source;
  std::string name;         // [study] name, else the file's stem
  std::string title;        // what the result prints: [study] description (reproduce: title)
  std::string description;  // [study] description
  // The design a design study varies (model, variables, goals, constraints);
  // nullptr for the other kinds.
  virtual const DesignStudy* design() const { return nullptr; }
};

class StudyKind {
 public:
  virtual ~StudyKind() = default;
  virtual std::string_view name() const = 0;
  virtual std::string_view description() const = 0;

  // A design study varies a model over a design space, records every case in
  // its study folder and resumes from it. Its failed points are results, not
  // failures of the study.
  virtual bool is_design_study() const { return false; }
  // A single evaluation: `--out` writes its time traces and spectra by default,
  // and the text output prints every case (other kinds print their first).
  virtual bool is_single_evaluation() const { return false; }

  // Throws UserError for any bad input.
  virtual std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                           const RunOptions& options) const = 0;
  // Runs a spec this kind parsed. Throws UserError only for input that cannot be
  // known before the run (a study folder that cannot be written).
  virtual StudyResult Run(const StudySpec& spec, const RunOptions& options) const = 0;
  // This kind's part of the report page (include/railopt/runner/report/kind_report.h).
  virtual std::unique_ptr<report::KindReport> MakeReport() const = 0;
};

// A kind whose run takes its own spec type. Parse made the spec, so Run turns
// it into that type here, once, for every kind.
template <class Spec>
class TypedStudyKind : public StudyKind {
 public:
  StudyResult Run(const StudySpec& spec, const RunOptions& options) const final {
    return RunSpec(static_cast<const Spec&>(spec), options);
  }

 protected:
  virtual StudyResult RunSpec(const Spec& spec, const RunOptions& options) const = 0;
};

// Adds a kind to the registry; false when a kind of that name is there
// already. Called at static initialization by a kind's registration line:
//   RAILOPT_REGISTER_STUDY_KIND(MyKind);
// in its own folder runner/kinds/<kind>/ (docs/architecture.md, "Adding a kind").
bool RegisterStudyKind(std::unique_ptr<StudyKind> kind);

#define RAILOPT_REGISTER_STUDY_KIND(KindType)                        \
  [[maybe_unused]] static const bool railopt_study_kind_registered = \
      ::railopt::runner::RegisterStudyKind(std::make_unique<KindType>())

// The kind named `name`, or nullptr.
const StudyKind* FindStudyKind(std::string_view name);
// The kind a study file names in [study] kind ("evaluate" when absent). Throws
// UserError naming the file and key for a kind this build does not have.
const StudyKind& StudyKindOf(const StudySource& source);
const StudyKind& StudyKindOf(const std::string& path);
// The kind of a study file without [study] kind (one evaluation).
const StudyKind& DefaultStudyKind();
// The registered kinds, by name.
std::vector<std::string> StudyKindNames();

// The kind a model study (a file a design study varies) must have: none, or the
// single-evaluation kind. Throws UserError at `where` (its study.kind) otherwise.
void CheckModelStudyKind(const SourceLocation& where, const std::string& kind);

// Reads and parses a study file in one step (Parse of the kind it names).
std::unique_ptr<StudySpec> ParseStudy(const StudySource& source, const RunOptions& options);

}  // namespace railopt::runner
