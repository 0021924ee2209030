# Shell functions the measurement scripts share (scripts/report-scale.sh,
# scripts/million-study.sh, scripts/case-database.sh): `source` it.

# best_of_three COMMAND...: seconds of the fastest of three runs of COMMAND.
best_of_three() {
  local best=""
  for _ in 1 2 3; do
    local start end
    start=$(date +%s.%N)
    "$@" > /dev/null 2>&1 || true
    end=$(date +%s.%N)
    best=$(/usr/bin/python3 -c "import sys; t=$end-$start; b='$best'; print(t if not b else min(t, float(b)))")
  done
  printf '%.2f' "$best"
}

# browser MODE URL: one headless Chromium run on URL, in a fresh profile:
# MODE screenshot (1400 x 3000: lays out and paints the page) or dom
# (--dump-dom).
browser() {
  local mode=$1 url=$2 profile chromium
  chromium=$(command -v chromium || command -v chromium-browser)
  profile=$(mktemp -d)
  local flags=(--headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking
               --disable-component-update --disable-sync --user-data-dir="$profile"
               --hide-scrollbars --window-size=1400,3000)
  if [ "$mode" = screenshot ]; then
    timeout 300 "$chromium" "${flags[@]}" --screenshot="$profile/shot.png" "$url"
  else
    timeout 300 "$chromium" "${flags[@]}" --dump-dom "$url"
  fi
  rm -rf "$profile"
}

# resume_copy FOLDER COPY KEEP: COPY, a copy of the study folder FOLDER with
# the cases after id KEEP deleted and its status set back to running, as a
# SIGKILL after case KEEP leaves it; `railopt resume COPY` continues it.
resume_copy() {
  rm -rf "$2"
  cp -r "$1" "$2"
  rm -f "$2/.railopt.lock"
  sqlite3 "$2/cases.sqlite" "DELETE FROM cases WHERE id > $3;
    UPDATE railopt_state SET value = 'running' WHERE key = 'status';
    DELETE FROM railopt_state WHERE key = 'summary';" > /dev/null
}
