#include <railopt/runner/serve/server.h>

#include <httplib.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include <sys/resource.h>

#include "json_api.h"
#include "page_html.h"
#include "study_view.h"
#include <railopt/core/error.h>
#include <railopt/runner/report/text.h>
#include <railopt/runner/serve/study_index.h>

namespace railopt::runner::serve {
namespace {

namespace fs = std::filesystem;

// Request threads: a page polls every few seconds; two threads serve several
// pages and leave the cores to the studies.
constexpr size_t kServerThreads = 2;
// The server's niceness (nice(1)): under a study on every core it gets about
// a tenth of a core's share, and the study keeps the rest.
constexpr int kServeNiceness = 10;

const char* const kJson = "application/json";

// Compares without stopping at the first difference (no timing hint).
bool SameSecret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string CookieToken(const httplib::Request& request) {
  const std::string cookies = request.get_header_value("Cookie");
  const std::string key = "railopt_token=";
  for (size_t at = cookies.find(key); at != std::string::npos; at = cookies.find(key, at + 1)) {
    if (at == 0 || cookies[at - 1] == ' ' || cookies[at - 1] == ';') {
      const size_t start = at + key.size();
      return cookies.substr(start, cookies.find(';', start) - start);
    }
  }
  return "";
}

void SendJson(httplib::Response& response, const nlohmann::json& body, int status = 200) {
  response.status = status;
  response.set_header("Cache-Control", "no-store");
  response.set_content(body.dump(), kJson);
}

}  // namespace

bool IsLoopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host == "[::1]" || host.rfind("127.", 0) == 0;
}

std::string NewToken() {
  std::random_device source;
  std::string token;
  char digits[9];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(digits, sizeof digits, "%08x", static_cast<unsigned>(source()));
    token += digits;
  }
  return token;
}

struct Dashboard::Impl {
  ServeOptions options;
  httplib::Server server;
  int port = 0;
  std::mutex mutex;
  std::map<std::string, std::string> folders;  // id -> study folder
  std::map<std::string, std::unique_ptr<StudyView>> views;

  // The study folder of an id (the folders searched again for one not seen).
  std::string Folder(const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!folders.count(id)) {
      for (const auto& folder : FindStudyFolders(options.roots)) folders[FolderId(folder)] = folder;
    }
    const auto it = folders.find(id);
    return it == folders.end() ? "" : it->second;
  }
  StudyView* View(const std::string& id) {
    const std::string folder = Folder(id);
    if (folder.empty()) return nullptr;
    std::lock_guard<std::mutex> lock(mutex);
    auto& view = views[id];
    if (!view) view = std::make_unique<StudyView>(folder);
    return view.get();
  }

  bool Authorized(const httplib::Request& request, httplib::Response& response) const {
    if (options.token.empty()) return true;
    if (request.has_param("token") && SameSecret(request.get_param_value("token"), options.token)) {
      response.set_header("Set-Cookie",
                          "railopt_token=" + options.token + "; Path=/; HttpOnly; SameSite=Strict");
      return true;
    }
    return SameSecret(CookieToken(request), options.token);
  }

  void Routes();
  void StudyRoutes();
};

void Dashboard::Impl::Routes() {
  server.set_pre_routing_handler(
      [this](const httplib::Request& request, httplib::Response& response) {
        if (Authorized(request, response)) return httplib::Server::HandlerResponse::Unhandled;
        response.status = 403;
        response.set_content(
            "403 Forbidden: this dashboard needs its access token (the URL "
            "`railopt serve` printed, with ?token=...).\n",
            "text/plain");
        return httplib::Server::HandlerResponse::Handled;
      });
  server.Get("/", [](const httplib::Request&, httplib::Response& response) {
    response.set_content(IndexPageHtml(), "text/html; charset=utf-8");
  });
  server.Get("/api/studies", [this](const httplib::Request&, httplib::Response& response) {
    SendJson(response, IndexJson(IndexStudies(options.roots)));
  });
  server.Get(R"(/study/([0-9a-f]+))",
             [this](const httplib::Request& request, httplib::Response& response) {
               if (Folder(request.matches[1]).empty()) {
                 response.status = 404;
                 response.set_content("no such study\n", "text/plain");
                 return;
               }
               response.set_content(StudyPageHtml(request.matches[1]), "text/html; charset=utf-8");
             });
  server.Get(R"(/study/([0-9a-f]+)/report\.html)",
             [this](const httplib::Request& request, httplib::Response& response) {
               const std::string folder = Folder(request.matches[1]);
               std::error_code error;
               const fs::path report = fs::path(folder) / "report.html";
               if (folder.empty() || !fs::is_regular_file(report, error)) {
                 response.status = 404;
                 response.set_content("no report.html in this study folder: `railopt report " +
                                          folder + "` writes it\n",
                                      "text/plain");
                 return;
               }
               response.set_content(report::ReadText(report), "text/html; charset=utf-8");
             });
  StudyRoutes();
}

void Dashboard::Impl::StudyRoutes() {
  // Runs `body` on the study's view: 404 for an unknown id, the message of a
  // UserError (a bad condition, a damaged database) as a 400, never a 500.
  auto on_view = [this](auto body) {
    return [this, body](const httplib::Request& request, httplib::Response& response) {
      StudyView* view = View(request.matches[1]);
      if (view == nullptr) return SendJson(response, ErrorJson("no such study"), 404);
      try {
        SendJson(response, body(*view, request));
      } catch (const UserError& error) {
        SendJson(response, ErrorJson(error.what()), 400);
      }
    };
  };
  server.Get(R"(/api/study/([0-9a-f]+))", on_view([this](StudyView& view, const httplib::Request&) {
               nlohmann::json state = view.State();
               state["entry"] = EntryJson(ReadStudyEntry(Folder(state["entry"])));
               return state;
             }));
  // What the page polls: the index entry alone (a few short reads); the page
  // asks for the rest only when the evaluations moved.
  server.Get(R"(/api/study/([0-9a-f]+)/status)",
             [this](const httplib::Request& request, httplib::Response& response) {
               const std::string folder = Folder(request.matches[1]);
               if (folder.empty()) return SendJson(response, ErrorJson("no such study"), 404);
               SendJson(response, EntryJson(ReadStudyEntry(folder)));
             });
  server.Get(R"(/api/study/([0-9a-f]+)/figures)",
             on_view([](StudyView& view, const httplib::Request& request) {
               return view.Figures(request.has_param("have")
                                       ? WholeNumber("have", request.get_param_value("have"))
                                       : -1);
             }));
  server.Get(R"(/api/study/([0-9a-f]+)/cases)",
             on_view([](StudyView& view, const httplib::Request& request) {
               return view.Cases(QueryFromParameters(request.params));
             }));
  server.Get(R"(/api/study/([0-9a-f]+)/case/([0-9]+))",
             on_view([](StudyView& view, const httplib::Request& request) {
               return view.Case(WholeNumber("case", request.matches[2]));
             }));
}

Dashboard::Dashboard(ServeOptions options) : impl_(std::make_unique<Impl>()) {
  for (const auto& root : options.roots) {
    std::error_code error;
    if (!fs::is_directory(root, error))
      throw UserError(SourceLocation{root, 0}, "", "no such folder to serve");
  }
  if (options.port < 0 || options.port > 65535) {
    throw UserError(SourceLocation{"<command line>", 0}, "port",
                    "expected a port 0..65535, got " + std::to_string(options.port));
  }
  if (!IsLoopback(options.host) && options.token.empty()) {
    throw UserError(SourceLocation{"<command line>", 0}, "host",
                    "serving on " + options.host + " (not loopback) needs an access token");
  }
  impl_->options = std::move(options);
  impl_->server.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
  impl_->Routes();
}

Dashboard::~Dashboard() { Stop(); }

void Dashboard::Bind() {
  const auto& o = impl_->options;
  if (o.port == 0) {
    impl_->port = impl_->server.bind_to_any_port(o.host);
  } else {
    impl_->port = impl_->server.bind_to_port(o.host, o.port) ? o.port : -1;
  }
  if (impl_->port <= 0) {
    throw UserError(SourceLocation{"<command line>", 0}, "port",
                    "cannot listen on " + o.host + ":" + std::to_string(o.port) +
                        " (in use? choose another with --port)");
  }
}

int Dashboard::port() const { return impl_->port; }

std::string Dashboard::Url() const {
  const auto& o = impl_->options;
  const std::string host =
      o.host.find(':') != std::string::npos && o.host[0] != '[' ? "[" + o.host + "]" : o.host;
  return "http://" + host + ":" + std::to_string(impl_->port) + "/" +
         (o.token.empty() ? "" : "?token=" + o.token);
}

void Dashboard::Run() { impl_->server.listen_after_bind(); }

void Dashboard::Stop() {
  if (impl_ && impl_->server.is_running()) impl_->server.stop();
}

int ServeCommand(ServeOptions options) {
  if (!IsLoopback(options.host) && options.token.empty()) options.token = NewToken();
  // An observer yields the cores to the studies it watches: the request
  // threads, started below, inherit this niceness. Not raised above what it
  // already is; a failure leaves the default priority.
  if (getpriority(PRIO_PROCESS, 0) < kServeNiceness) setpriority(PRIO_PROCESS, 0, kServeNiceness);
  Dashboard dashboard(std::move(options));
  dashboard.Bind();
  std::printf("railopt serve: read-only dashboard at %s\n", dashboard.Url().c_str());
  std::fflush(stdout);
  dashboard.Run();
  return 0;
}

}  // namespace railopt::runner::serve
