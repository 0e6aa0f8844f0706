#!/usr/bin/env bash
# make_recordings.sh OUTDIR [--small]: writes ROS recordings of the bundled sample into OUTDIR with
# independent writers (rosbags, mcap; tests/ros/make_recordings.py), in a venv at OUTDIR/venv.
# Exit 77 (ctest's skip) when the venv or the pinned packages cannot be installed (no network).
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 OUTDIR [--small]" >&2
  exit 2
fi
out=$1
shift
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# Pinned: the same versions write the same bytes. rosbags 0.10.x runs on Python 3.11 (Debian 12).
pins=(rosbags==0.10.11 mcap==1.2.2 lz4==4.3.3 zstandard==0.23.0 numpy==2.2.6 ruamel.yaml==0.18.10)
venv="$out/venv"
mkdir -p "$out"
stamp="$venv/.camimu_pins"
if [[ ! -x "$venv/bin/python" || ! -f "$stamp" || "$(cat "$stamp")" != "${pins[*]}" ]]; then
  rm -rf "$venv"
  if ! python3 -m venv "$venv" >"$out/venv.log" 2>&1; then
    echo "make_recordings: SKIP: cannot create a Python venv at $venv (see $out/venv.log; Debian: apt-get install python3-venv)"
    exit 77
  fi
  if ! "$venv/bin/pip" install --quiet --disable-pip-version-check "${pins[@]}" >>"$out/venv.log" 2>&1; then
    echo "make_recordings: SKIP: pip cannot install ${pins[*]} (no network?; see $out/venv.log)"
    rm -rf "$venv"
    exit 77
  fi
  echo "${pins[*]}" >"$stamp"
fi
exec "$venv/bin/python" "$here/make_recordings.py" --out "$out" "$@"
