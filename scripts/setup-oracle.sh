#!/usr/bin/env bash
# Installs the OpenCascade oracle environment (pinned) into a virtualenv outside the work tree,
# so repeated CI runs on the same machine reuse it. Prints the venv's python path on its last line.
# Tests find the interpreter through RECAD_ORACLE_PYTHON (set by scripts/test.sh) or this default.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
reqs=("$here"/tests/oracle/requirements*.txt)
dir="${RECAD_ORACLE_DIR:-$HOME/.cache/recad/oracle-venv}"
stamp="$dir/.recad-stamp"
want=$(cat "${reqs[@]}" | sha256sum | cut -d' ' -f1)
if [ -x "$dir/bin/python" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  echo "$dir/bin/python"; exit 0
fi
mkdir -p "$(dirname "$dir")"
[ -x "$dir/bin/python" ] || python3 -m venv "$dir" >&2
for r in "${reqs[@]}"; do
  "$dir/bin/python" -m pip install --quiet --disable-pip-version-check -r "$r" >&2
done
# Fail here, not inside a test, if the environment does not import.
"$dir/bin/python" -c "import OCP, build123d; from OCP.STEPControl import STEPControl_Reader" >&2
echo "$want" > "$stamp"
echo "$dir/bin/python"
