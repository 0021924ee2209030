// The report page's style: inline CSS, no web font, nothing fetched.
#include <railopt/runner/report/page.h>

namespace railopt::runner::report {

const char* const kStyle = R"(
body { font-family: "DejaVu Sans", Arial, Helvetica, sans-serif; color: #222; margin: 20px auto;
       max-width: 1290px; padding: 0 16px; font-size: 14px; line-height: 1.4; background: #fff; }
h1 { font-size: 22px; margin: 0 0 4px 0; }
h2 { font-size: 18px; margin: 30px 0 10px 0; border-bottom: 2px solid #0072B2; padding-bottom: 3px; }
h3 { font-size: 15px; margin: 18px 0 8px 0; color: #0b3c68; }
h4 { font-size: 14px; margin: 14px 0 6px 0; }
p.sub { color: #555; margin: 0 0 12px 0; }
nav a { margin-right: 14px; color: #0072B2; text-decoration: none; }
table { border-collapse: collapse; font-size: 12.5px; margin: 6px 0; }
th, td { border: 1px solid #cfd6dd; padding: 3px 8px; vertical-align: top; }
th { background: #eef3f8; text-align: left; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.good { color: #1a7f37; } td.bad { color: #b42318; font-weight: 600; }
.dim { color: #777; } td.reason { max-width: 420px; font-size: 11.5px; }
table.stats th { width: 260px; }
.scroll { overflow-x: auto; max-width: 100%; }
.figs { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
figure { margin: 0; border: 1px solid #e2e6ea; border-radius: 3px; background: #fff; }
figure svg { display: block; }
figcaption { font-size: 11.5px; color: #555; padding: 2px 8px 6px 8px; max-width: 584px; }
pre { background: #f6f8fa; border: 1px solid #e2e6ea; padding: 10px; overflow-x: auto; font-size: 12px; }
.warn { background: #fff4e0; border-left: 4px solid #E69F00; padding: 6px 10px; margin: 8px 0; }
footer { margin-top: 36px; color: #777; font-size: 12px; border-top: 1px solid #ddd; padding-top: 8px; }
)";

}  // namespace railopt::runner::report
