#!/usr/bin/env bash
# Tests scripts/plot_design.py with the real `tkasim geometry design` (argument 1: the tkasim
# binary; argument 2: a scratch folder): a non-empty PNG with the three views for the built-in
# default design and for studies/models/dm_cr.toml (imported CAD geometry), and clear failures
# (message, exit 2, no traceback) for a file that is not a design, a missing file and a model
# tkasim rejects; then scripts/plot_vtk_frame.py on `tkasim export-vtk` of a short real run.
# Prints 'N passed, N failed'; exits 1 if anything failed.
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
tkasim="$1"
work="$2"
PY="${PYTHON:-/usr/bin/python3}"
rm -rf "$work" && mkdir -p "$work"
export PYTHONDONTWRITEBYTECODE=1 MPLCONFIGDIR="$work/mpl"
passed=0
failed=0
pass() { passed=$((passed + 1)); echo "PASS  $1"; }
fail() { failed=$((failed + 1)); echo "FAIL  $1${2:+: $2}"; }

picture() {  # picture NAME OUT.png [MODEL]
  local name="$1" png="$2"; shift 2
  if "$PY" "$repo/scripts/plot_design.py" "$@" --tkasim "$tkasim" -o "$png" \
      --json-out "${png%.png}.json" >"$work/$name.out" 2>"$work/$name.err"; then
    if [ -s "$png" ] && [ "$(head -c 4 "$png" | tail -c 3)" = "PNG" ] &&
        [ "$(stat -c %s "$png")" -gt 20000 ]; then
      pass "$name: PNG written ($(stat -c %s "$png") bytes)"
    else
      fail "$name" "no PNG or too small"
    fi
    "$PY" - "${png%.png}.json" "$@" <<'PY' >"$work/$name.check" 2>&1 && pass "$name: design JSON holds the insert, clouds and pairs" || fail "$name" "$(tail -n 3 "$work/$name.check")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["format"] == "tkasim-design", d.get("format")
names = {s["name"] for s in d["surfaces"]}
assert {"insert.medial_plateau", "insert.lateral_plateau", "femur.trochlea"} <= names, names
clouds = {c["name"] for c in d["clouds"]}
assert {"femur.medial_condyle", "femur.lateral_condyle", "patella.dome"} <= clouds, clouds
for s in d["surfaces"]:
    assert len(s["triangles"]) > 50 and len(s["hull"]) >= 3, s["name"]
pairs = {p["name"] for p in d["pairs"]}
assert {"medial_tf", "lateral_tf", "patellofemoral"} <= pairs, pairs
if len(sys.argv) == 2:  # the default design is posterior-stabilised: cam and post
    assert "insert.posterior_post" in names and "femur.posterior_cam" in clouds
# the condyles rest on their plateaus at the initial pose: lowest condyle point near the plateau
lo = min(p[1] for c in d["clouds"] if c["name"] == "femur.medial_condyle" for p in c["points"])
hi = max(p[1] for s in d["surfaces"] if s["name"] == "insert.medial_plateau" for p in s["points"])
assert abs(lo - hi) < 10, (lo, hi)
PY
  else
    fail "$name" "exit $?: $(tail -n 3 "$work/$name.err")"
  fi
}

picture "default design" "$work/default_design.png"
picture "dm_cr design" "$work/dm_cr_design.png" "$repo/studies/models/dm_cr.toml"

expect_failure() {  # expect_failure NAME TEXT ARGS...
  local name="$1" text="$2"; shift 2
  "$PY" "$repo/scripts/plot_design.py" "$@" --tkasim "$tkasim" -o "$work/bad.png" >"$work/neg.out" 2>"$work/neg.err"
  local rc=$?
  if [ $rc -ne 2 ]; then fail "$name" "exit $rc (expected 2)"
  elif grep -q Traceback "$work/neg.err"; then fail "$name" "traceback: $(tail -n 2 "$work/neg.err")"
  elif ! grep -qF -- "$text" "$work/neg.err"; then fail "$name" "message lacks '$text': $(cat "$work/neg.err")"
  else pass "$name"; fi
}
echo '{"format": "something-else"}' >"$work/other.json"
printf '[design]\nno_such_key = 1\n' >"$work/bad_model.toml"
expect_failure "plot_design rejects a JSON that is not a design" "is not a tkasim design file" "$work/other.json"
expect_failure "plot_design rejects a missing file" "no such file" "$work/missing.toml"
expect_failure "plot_design reports a model tkasim rejects" "no_such_key" "$work/bad_model.toml"
[ -e "$work/bad.png" ] && fail "no PNG after a failure" || pass "no PNG after a failure"

# scripts/plot_vtk_frame.py on a ParaView export of a short real run
if "$tkasim" run "$here/short_bend.toml" -o "$work/short_bend.h5" >"$work/run.out" 2>&1 &&
    "$tkasim" export-vtk "$work/short_bend.h5" -o "$work/vtk" --frames 4 >"$work/export.out" 2>&1; then
  if "$PY" "$repo/scripts/plot_vtk_frame.py" "$work/vtk/c0000.pvd" -o "$work/frames.png" --dpi 60 \
      >"$work/frames.out" 2>"$work/frames.err" && [ "$(head -c 4 "$work/frames.png" | tail -c 3)" = "PNG" ]; then
    pass "plot_vtk_frame draws frames of the export"
  else
    fail "plot_vtk_frame" "$(tail -n 3 "$work/frames.err")"
  fi
  "$PY" "$repo/scripts/plot_vtk_frame.py" "$work/other.json" -o "$work/bad_frames.png" >/dev/null 2>"$work/neg.err"
  rc=$?
  if [ $rc -eq 2 ] && grep -q "is not a ParaView collection" "$work/neg.err" && ! grep -q Traceback "$work/neg.err"; then
    pass "plot_vtk_frame rejects a file that is not a .pvd"
  else
    fail "plot_vtk_frame rejects a file that is not a .pvd" "exit $rc: $(cat "$work/neg.err")"
  fi
else
  fail "tkasim run + export-vtk of the short bend" "$(tail -n 3 "$work/run.out" "$work/export.out")"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
