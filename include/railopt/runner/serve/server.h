// `railopt serve [DIR...]`: the dashboard's HTTP server (cpp-httplib) and its
// routes. Read-only: every route is a GET that reads the study folders; none
// writes to them. On a loopback address (the default 127.0.0.1:8765) anyone
// on the machine may read; on another interface (--host) every request must
// carry the access token, as Jupyter's does: in the URL (?token=...), which
// sets a cookie for the page's own requests; without it, 403.
//
//   GET /                          the index page (page_html.cc)
//   GET /study/ID                  a study's page
//   GET /study/ID/report.html      the folder's static report, when written
//   GET /api/studies               IndexJson (json_api.h)
//   GET /api/study/ID              StudyView::State with the index entry
//   GET /api/study/ID/status       the index entry alone (what the page polls)
//   GET /api/study/ID/figures      StudyView::Figures (?have=VERSION)
//   GET /api/study/ID/cases        StudyView::Cases (?where=&order=&desc=&offset=&limit=)
//   GET /api/study/ID/case/N       StudyView::Case
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace railopt::runner::serve {

struct ServeOptions {
  std::vector<std::string> roots;  // the folders to search for studies
  std::string host = "127.0.0.1";
  int port = 8765;    // 0: any free port (tests)
  std::string token;  // required of every request when not empty
};

// Whether `host` names this machine's loopback interface (127.0.0.0/8, ::1,
// localhost).
bool IsLoopback(const std::string& host);
// 32 hex digits from std::random_device (the kernel's random source).
std::string NewToken();

class Dashboard {
 public:
  // UserError for a folder that does not exist, a port outside 0..65535, or a
  // non-loopback host without a token.
  explicit Dashboard(ServeOptions options);
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;

  // Binds host:port; UserError when it cannot (the port in use).
  void Bind();
  int port() const;
  // The URL to open (with the token when there is one).
  std::string Url() const;
  // Serves until Stop(); Bind() first.
  void Run();
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The command: binds, prints the URL on stdout, serves until killed (Ctrl-C).
// A non-loopback host gets a fresh token.
int ServeCommand(ServeOptions options);

}  // namespace railopt::runner::serve
