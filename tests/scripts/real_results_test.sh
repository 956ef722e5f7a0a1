#!/usr/bin/env bash
# Runs the analysis scripts on a results file made by the real `tkasim run` (argument 1: the
# tkasim binary; argument 2: a scratch folder).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
tkasim="$1"
work="$2"
mkdir -p "$work"
"$tkasim" run "$here/short_bend.toml" -o "$work/short_bend.h5"
exec bash "$here/test_scripts.sh" "$work/short_bend.h5"
