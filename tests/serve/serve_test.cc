#include <railopt/runner/serve/server.h>

#include <gtest/gtest.h>
#include <httplib.h>
#include <sys/stat.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "test_files.h"
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/serve/study_index.h>

namespace railopt::runner::serve {
namespace {

using railopt::testing::TempDir;
namespace fs = std::filesystem;

// A two-objective study's text: the kind's own parser reads it for the
// figures (its model study is missing: a warning, not an error).
const char* const kStudyText = R"(
[study]
kind = "pareto"
model = "missing-model.toml"
[[variables]]
key = "control.ca"
min = 0.0
max = 1.0
[objectives]
metrics = ["f1", "f2"]
reference_point = [2.0, 2.0]
)";

RecorderMetadata Meta() {
  RecorderMetadata m;
  m.study_path = "/tmp/front-study.toml";
  m.study_text = kStudyText;
  m.study_hash = ContentHash(kStudyText);
  m.code_version = "test";
  m.kind = "pareto";
  return m;
}

// Case i of a front: f1 = x, f2 = 1 - x on every third, dominated otherwise.
RecordedCase FrontCase(int i) {
  RecordedCase c;
  const double x = 0.01 * i;
  c.point = {x};
  c.inputs = {{"control.ca", x}};
  const double f1 = x, f2 = (i % 3 == 0 ? 1.0 : 1.5) - x;
  c.metrics.Add("f1", f1);
  c.metrics.Add("f2", f2);
  c.objectives = {f1, f2};
  c.constraints = {-1.0};
  return c;
}

// A study folder of `cases` cases whose run ended with `status`.
void WriteStudy(const std::string& directory, int cases, const std::string& status) {
  auto recorder = CaseRecorder::Create(directory, Meta(), false);
  recorder->SetState("status", "running");
  for (int i = 1; i <= cases; ++i) recorder->Record(FrontCase(i));
  recorder->Flush();
  recorder->SetState("status", status);
  // The summary names the objectives (the study text's model is missing, so
  // its parser cannot).
  recorder->SetState("summary", R"({"objectives": ["f1", "f2"]})");
}

const StudyEntry* Find(const std::vector<StudyEntry>& entries, const std::string& folder) {
  for (const auto& e : entries) {
    if (fs::path(e.directory).filename() == folder) return &e;
  }
  return nullptr;
}

TEST(StudyIndex, ListsAFolderWithoutAStudyAsSuch) {
  TempDir dir;
  dir.Write("notes/readme.txt", "not a study");
  const auto entries = IndexStudies({dir.path() + "/notes"});
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_FALSE(entries[0].is_study);
  EXPECT_EQ(entries[0].status, "not a study");
  EXPECT_NE(entries[0].note.find("no cases.sqlite"), std::string::npos) << entries[0].note;
}

TEST(StudyIndex, DamagedDatabaseShowsItsErrorOnItsOwnRowAndTheOthersRead) {
  TempDir dir;
  WriteStudy(dir.path() + "/good", 30, "complete");
  dir.Write("damaged/cases.sqlite", std::string(4096, 'x'));
  const auto entries = IndexStudies({dir.path()});
  ASSERT_EQ(entries.size(), 2u);
  const StudyEntry* damaged = Find(entries, "damaged");
  const StudyEntry* good = Find(entries, "good");
  ASSERT_TRUE(damaged && good);
  EXPECT_NE(damaged->error.find("not a case database"), std::string::npos) << damaged->error;
  EXPECT_TRUE(good->error.empty()) << good->error;
  EXPECT_EQ(good->evaluations, 30);
  EXPECT_EQ(good->kind, "pareto");
  EXPECT_EQ(good->status, "complete");
}

TEST(StudyIndex, RunningWhileTheFolderLockIsHeldThenCompleteOrFailed) {
  TempDir dir;
  const std::string folder = dir.path() + "/study";
  {
    auto recorder = CaseRecorder::Create(folder, Meta(), false);
    recorder->SetState("status", "running");
    recorder->Record(FrontCase(1));
    recorder->Flush();
    EXPECT_TRUE(FolderLockHeld(folder));
    EXPECT_EQ(ReadStudyEntry(folder).status, "running");
  }
  // The recorder is gone with its lock; its status still says running: the
  // run ended without recording its end (as a SIGKILL leaves it).
  EXPECT_FALSE(FolderLockHeld(folder));
  EXPECT_EQ(ReadStudyEntry(folder).status, "failed");
  EXPECT_EQ(ReadStudyEntry(folder).recorded_status, "running");
  EXPECT_EQ(DashboardStatus(ParseStudyStatus("complete"), false), "complete");
  EXPECT_EQ(DashboardStatus(ParseStudyStatus("interrupted"), false), "stopped");
  EXPECT_EQ(DashboardStatus(ParseStudyStatus("budget-spent"), false), "stopped");
  EXPECT_EQ(DashboardStatus(ParseStudyStatus("complete"), true), "running");
  EXPECT_EQ(DashboardStatus(ParseStudyStatus("running"), false), "failed");
  EXPECT_EQ(DashboardStatus(std::nullopt, false), "failed");
}

// `text` percent-encoded for a query parameter.
std::string Encoded(const std::string& text) {
  std::string out;
  char escaped[4];
  for (const unsigned char c : text) {
    if (std::isalnum(c) || c == '_' || c == '.') {
      out += static_cast<char>(c);
    } else {
      std::snprintf(escaped, sizeof escaped, "%%%02X", c);
      out += escaped;
    }
  }
  return out;
}

// A dashboard on 127.0.0.1 (any port) or on 0.0.0.0 with a token, serving on
// its own thread.
class Served {
 public:
  Served(const std::string& root, const std::string& host, const std::string& token)
      : dashboard_(ServeOptions{{root}, host, 0, token}) {
    dashboard_.Bind();
    thread_ = std::thread([this] { dashboard_.Run(); });
  }
  ~Served() {
    dashboard_.Stop();
    thread_.join();
  }
  httplib::Result Get(const std::string& path, const httplib::Headers& headers = {}) {
    httplib::Client client("127.0.0.1", dashboard_.port());
    return client.Get(path, headers);
  }

 private:
  Dashboard dashboard_;
  std::thread thread_;
};

TEST(DashboardServer, NonLoopbackBindNeedsItsTokenOn403) {
  TempDir dir;
  WriteStudy(dir.path() + "/study", 5, "complete");
  EXPECT_THROW(Dashboard(ServeOptions{{dir.path()}, "0.0.0.0", 0, ""}), UserError);
  const std::string token = NewToken();
  ASSERT_EQ(token.size(), 32u);
  Served served(dir.path(), "0.0.0.0", token);
  for (const char* path : {"/", "/api/studies", "/api/study/0123"}) {
    const auto without = served.Get(path);
    ASSERT_TRUE(without) << path;
    EXPECT_EQ(without->status, 403) << path;
  }
  EXPECT_EQ(served.Get("/api/studies?token=" + std::string(32, '0'))->status, 403);
  const auto with = served.Get("/api/studies?token=" + token);
  ASSERT_TRUE(with);
  EXPECT_EQ(with->status, 200);
  EXPECT_NE(with->get_header_value("Set-Cookie").find(token), std::string::npos);
  // The page's own requests carry the cookie the URL's token set.
  EXPECT_EQ(served.Get("/api/studies", {{"Cookie", "railopt_token=" + token}})->status, 200);
  EXPECT_EQ(served.Get("/", {{"Cookie", "railopt_token=nope"}})->status, 403);
}

// A complete study of `cases` cases in a temporary folder, served on loopback.
struct ServedStudy {
  explicit ServedStudy(int cases) {
    WriteStudy(folder, cases, "complete");
    served.emplace(dir.path(), "127.0.0.1", "");
  }
  TempDir dir;
  const std::string folder = dir.path() + "/study";
  const std::string api = "/api/study/" + FolderId(folder);
  std::optional<Served> served;
};

TEST(DashboardServer, BadWhereReturnsTheParsersMessageNotA500) {
  ServedStudy study(20);
  Served& served = *study.served;
  const std::string& api = study.api;
  const auto bad = served.Get(api + "/cases?where=" + Encoded("f1 <<< 2"));
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  const auto message = nlohmann::json::parse(bad->body).value("error", std::string());
  EXPECT_NE(message.find("invalid condition 'f1 <<< 2'"), std::string::npos) << message;
  // Another statement after the condition is refused by the same check.
  const auto two = served.Get(api + "/cases?where=" + Encoded("1; DROP TABLE cases"));
  EXPECT_EQ(two->status, 400);
  const auto unknown = served.Get(api + "/cases?order=nope");
  EXPECT_EQ(unknown->status, 400);
  // A good condition, ordered by a metric: the page and the count.
  const auto good =
      served.Get(api + "/cases?where=" + Encoded("f1 < 0.105") + "&order=f2&desc=1&limit=3");
  ASSERT_EQ(good->status, 200) << good->body;
  const auto page = nlohmann::json::parse(good->body);
  EXPECT_EQ(page["matching"], 10);
  ASSERT_EQ(page["cases"].size(), 3u);
  const double first = page["cases"][0]["metrics"]["f2"],
               second = page["cases"][1]["metrics"]["f2"];
  EXPECT_GE(first, second);
}

// Every file below `folder`: size, modification time (ns) and content.
std::map<std::string, std::tuple<std::uintmax_t, long long, std::string>> Snapshot(
    const std::string& folder) {
  std::map<std::string, std::tuple<std::uintmax_t, long long, std::string>> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    struct stat info {};
    ::stat(entry.path().c_str(), &info);
    const long long mtime_ns =
        static_cast<long long>(info.st_mtim.tv_sec) * 1000000000LL + info.st_mtim.tv_nsec;
    files[entry.path().string()] = {
        entry.is_regular_file() ? entry.file_size() : 0, mtime_ns,
        entry.is_regular_file() ? railopt::testing::ReadText(entry.path().string()) : ""};
  }
  return files;
}

TEST(DashboardServer, NeverWritesToTheStudyFolder) {
  TempDir dir;
  const std::string folder = dir.path() + "/study";
  WriteStudy(folder, 200, "complete");
  const auto before = Snapshot(dir.path());
  ASSERT_TRUE(before.count(folder + "/cases.sqlite"));
  {
    Served served(dir.path(), "127.0.0.1", "");
    const std::string id = FolderId(folder), api = "/api/study/" + id;
    for (const std::string& path : std::vector<std::string>{
             "/", "/api/studies", "/study/" + id, api, api + "/status", api + "/figures",
             api + "/figures?have=3", api + "/cases", api + "/cases?order=f1&desc=1&offset=10",
             api + "/cases?where=f1%20%3E%200.5", api + "/case/7",
             "/study/" + id + "/report.html"}) {
      const auto response = served.Get(path);
      ASSERT_TRUE(response) << path;
      EXPECT_TRUE(response->status == 200 || path.ends_with("report.html")) << path;
    }
    const auto figures = nlohmann::json::parse(served.Get(api + "/figures")->body);
    EXPECT_NE(figures.value("html", std::string()).find("<svg"), std::string::npos)
        << figures.dump().substr(0, 400);
  }
  EXPECT_EQ(Snapshot(dir.path()), before)
      << "the dashboard changed, added or removed a file in the study folder";
}

// What the page polls is the index entry alone; the figures are drawn once
// per set of cases and, asked for again with their version, not sent again.
TEST(DashboardServer, StatusIsTheEntryAndFiguresAreCached) {
  ServedStudy study(120);
  Served& served = *study.served;
  const std::string& api = study.api;
  const auto status = nlohmann::json::parse(served.Get(api + "/status")->body);
  EXPECT_EQ(status.value("evaluations", -1), 120);
  EXPECT_EQ(status.value("status", std::string()), "complete");
  EXPECT_FALSE(status.contains("progress")) << status.dump().substr(0, 400);
  const auto first = nlohmann::json::parse(served.Get(api + "/figures")->body);
  ASSERT_TRUE(first.contains("html")) << first.dump().substr(0, 400);
  EXPECT_EQ(first.value("evaluations", -1), 120);
  const std::string version = std::to_string(first.value("version", -1));
  const auto again = nlohmann::json::parse(served.Get(api + "/figures?have=" + version)->body);
  EXPECT_FALSE(again.contains("html")) << again.dump().substr(0, 400);
  EXPECT_EQ(again.value("version", -2), first.value("version", -1));
}

}  // namespace
}  // namespace railopt::runner::serve
