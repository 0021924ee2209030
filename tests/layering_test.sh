#!/usr/bin/env bash
# Dependencies point one way: src/ (core) <- optim/ <- runner/ <- apps/ and
# src/ <- identify/ <- runner/; optim/ and identify/ are independent of each
# other. Fails if a file includes a header of a layer above its own or beside it.
set -u
root=${1:-.}
status=0
check() {  # check DIR FORBIDDEN_PREFIX...
  local dir=$1; shift
  for prefix in "$@"; do
    hits=$(grep -rnE "#include +\"${prefix}/" "$root/$dir" --include='*.h' --include='*.cc' 2>/dev/null)
    if [ -n "$hits" ]; then
      echo "layering violation: $dir/ must not include $prefix/ headers:"; echo "$hits"; status=1
    fi
  done
}
check src optim identify runner apps
check optim identify runner apps
check identify optim runner apps
check runner apps
[ $status -eq 0 ] && echo "layering ok"
exit $status
