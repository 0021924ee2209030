#!/usr/bin/env bash
# Browser check of `railopt report`: runs two small real studies with
# --out (a vehicle Pareto study over the local controller's gains and a
# pneumatic Pareto study over kf, valve size and dead volume), writes their
# reports, and loads each page in Debian's headless Chromium:
#  - the DOM Chromium built holds every section and all the figures (--dump-dom);
#  - the browser log shows no JavaScript error and no network request (the page
#    is self-contained: a request for anything but the page itself fails here);
#  - the screenshot is not blank: decoded with zlib/struct (no PIL), it has a
#    sizeable non-white fraction, real pixel variance, and pixels of the plot
#    palette (the chosen designs' blue/vermillion/green lines and markers).
# Usage: report_browser_test.sh RAILOPT_BINARY SOURCE_DIR
# Exit 77 (skipped) only when no chromium can be found or installed.
set -euo pipefail
railopt=$1
source_dir=$2

chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ] && [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium \
    >/dev/null 2>&1 || true
  chromium=$(command -v chromium || true)
fi
if [ -z "$chromium" ]; then
  echo "SKIP: chromium is not installed (scripts/install-deps.sh installs it)"
  exit 77
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Two short studies: the shipped Pareto studies with a smaller budget.
sed -e "s#^model = \"vehicle.toml\"#model = \"$source_dir/studies/vehicle.toml\"#" \
    -e 's/^population = .*/population = 24/' -e 's/^max_evaluations = .*/max_evaluations = 480/' \
    "$source_dir/studies/pareto-ride-power.toml" > "$work/vehicle-front.toml"
sed -e "s#^model = \"airmass.toml\"#model = \"$source_dir/studies/airmass.toml\"#" \
    -e 's/^population = .*/population = 12/' -e 's/^max_evaluations = .*/max_evaluations = 96/' \
    "$source_dir/studies/pareto-pneumatic-flow.toml" > "$work/pneumatic-front.toml"

fail() { echo "FAIL: $*"; exit 1; }

check_page() {
  local name=$1 expect_traces=$2
  local dir="$work/$name"
  "$railopt" run "$work/$name.toml" --out "$dir" --quiet > "$work/$name.stdout" ||
    fail "$name: railopt run failed"
  "$railopt" report "$dir" || fail "$name: railopt report failed"
  [ -s "$dir/report.html" ] || fail "$name: no report.html"

  local profile="$work/profile-$name"
  mkdir -p "$profile"
  local flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
               --disable-background-networking --disable-component-update --disable-sync
               --user-data-dir="$profile" --hide-scrollbars --window-size=1400,3000)
  timeout 120 "$chromium" "${flags[@]}" --enable-logging=stderr --v=0 \
    --log-net-log="$work/$name.netlog.json" \
    --screenshot="$work/$name.png" "file://$dir/report.html" \
    > "$work/$name.chromium.out" 2> "$work/$name.chromium.log" ||
    fail "$name: chromium --screenshot failed (log: $(tail -5 "$work/$name.chromium.log"))"
  timeout 120 "$chromium" "${flags[@]}" --dump-dom "file://$dir/report.html" \
    > "$work/$name.dom" 2> "$work/$name.dom.log" || fail "$name: chromium --dump-dom failed"

  # Script errors and failed loads are logged by Chromium as console messages
  # (INFO:CONSOLE:LINE] "Uncaught ...") or net errors.
  if grep -E "Uncaught|CONSOLE[:(]|ERR_(FILE_NOT_FOUND|NAME_NOT_RESOLVED|INTERNET_DISCONNECTED|BLOCKED|CONNECTION)|Failed to load resource" \
       "$work/$name.chromium.log" "$work/$name.dom.log"; then
    fail "$name: the browser reported an error while loading the page"
  fi

  python3 - "$work/$name.dom" "$work/$name.png" "$name" "$expect_traces" "$work/$name.netlog.json" <<'PY'
import json, re, struct, sys, zlib

dom_path, png_path, name, expect_traces = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] == "1"
dom = open(dom_path, encoding="utf-8").read()
errors = []

# Network requests the page made: in Chromium's net log they carry the page's
# (file://) network isolation key; the browser's own background requests do not.
text = open(sys.argv[5], encoding="utf-8", errors="replace").read()
try:
    netlog = json.loads(text)
except ValueError:  # a log cut short: close it
    netlog = json.loads(text.rstrip().rstrip(",") + "]}")
page_requests = sorted({e["params"]["url"] for e in netlog.get("events", [])
                        if isinstance(e.get("params"), dict) and "url" in e["params"]
                        and str(e["params"].get("network_isolation_key", "")).startswith("file://")
                        and not e["params"]["url"].startswith("file:")})
if page_requests:
    errors.append("the page requested %s" % ", ".join(page_requests))
for section in ['id="statistics"', 'id="front"', 'id="variables"', 'id="best"', 'id="chosen"', 'id="study"']:
    if section not in dom:
        errors.append("section %s missing from the DOM" % section)
svgs = dom.count("<svg")
if svgs < 8:
    errors.append("only %d SVG figures in the DOM" % svgs)
if "Pareto front" not in dom or "knee" not in dom:
    errors.append("no Pareto front with its knee")
if expect_traces and "Valve effective area" not in dom:
    errors.append("no pneumatic time traces")
if not expect_traces and "1/3-octave spectrum vs ISO 2631 (1974)" not in dom:
    errors.append("no 1/3-octave spectra against the ISO curves")
if re.search(r"<script", dom):
    errors.append("the page has a script")

def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit("%s: not a PNG" % path)
    pos, idat = 8, b""
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or interlace != 0 or ctype not in (2, 6):
                raise SystemExit("unsupported PNG layout (depth %d, type %d)" % (depth, ctype))
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev, p = [], bytearray(stride), 0
    for _ in range(h):
        f = raw[p]
        line = bytearray(raw[p + 1:p + 1 + stride])
        p += 1 + stride
        if f == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif f == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif f == 3:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + (a + prev[i]) // 2) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows

w, h, bpp, rows = read_png(png_path)
total = non_white = palette = 0
s = s2 = 0.0
# Colours only the figures use (the headings' rule is #0072B2, so not that):
# the feasible cloud #7fa7c9, the front #0b3c68, infeasible points #E69F00,
# within a tolerance for anti-aliasing.
targets = [(0x7F, 0xA7, 0xC9), (0x0B, 0x3C, 0x68), (0xE6, 0x9F, 0x00)]
for row in rows[::3]:  # every third row is plenty for the statistics
    for i in range(0, len(row), bpp * 2):
        r, g, b = row[i], row[i + 1], row[i + 2]
        total += 1
        y = 0.299 * r + 0.587 * g + 0.114 * b
        s += y
        s2 += y * y
        if y < 245:
            non_white += 1
        for tr, tg, tb in targets:
            if abs(r - tr) < 40 and abs(g - tg) < 40 and abs(b - tb) < 40:
                palette += 1
                break
mean = s / total
variance = s2 / total - mean * mean
fraction = non_white / total
print("%s: %dx%d screenshot, non-white %.1f %%, luminance std %.1f, palette pixels %d, %d figures"
      % (name, w, h, 100 * fraction, variance ** 0.5, palette, svgs))
if w != 1400 or h != 3000:
    errors.append("screenshot is %dx%d, expected 1400x3000" % (w, h))
if fraction < 0.03:
    errors.append("screenshot nearly blank (%.2f %% non-white)" % (100 * fraction))
if variance < 100.0:
    errors.append("screenshot has no contrast (luminance variance %.1f)" % variance)
if palette < 500:
    errors.append("screenshot shows almost no plot colour (%d palette pixels)" % palette)
if errors:
    print("\n".join("FAIL: %s: %s" % (name, e) for e in errors))
    sys.exit(1)
PY
}

check_page vehicle-front 0
check_page pneumatic-front 1
echo "report browser check passed"
