// The files a design study reads besides its own study file: the model study
// file, the files it includes, and every data file a path key names (a track
// PSD table, a wheel-rail profile, an actuator table). Each is recorded with
// the hash of its content when the study starts, so that `resume` refuses to
// continue a study whose inputs changed and names the file that did.
#pragma once

#include <string>
#include <vector>

#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

struct InputFile {
  std::string role;  // "model study", "include", or the path key ("track.psd_file")
  std::string path;  // absolute
  std::string hash;  // ContentHash of the file's content
};

// The inputs of a model study with its study's assignments (set and --set)
// applied. A file that cannot be read is a UserError naming it.
std::vector<InputFile> StudyInputFiles(const ModelStudy& model_study,
                                       const std::vector<Assignment>& set);

std::string InputFilesJson(const std::vector<InputFile>& files);

// Throws UserError (naming the study folder and the first file that changed,
// appeared or vanished) unless `now` matches the `recorded` JSON.
void CheckInputFilesUnchanged(const std::string& recorded_json, const std::vector<InputFile>& now,
                              const std::string& directory);

}  // namespace railopt::runner
