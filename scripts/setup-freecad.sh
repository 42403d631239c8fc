#!/usr/bin/env bash
# Installs Debian's FreeCAD (headless `freecadcmd`) as the second reader for the interop tests.
# Idempotent: does nothing when freecadcmd is already on PATH. Needs root (CI runs as root).
set -euo pipefail
if command -v freecadcmd >/dev/null 2>&1; then
  command -v freecadcmd; exit 0
fi
sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update >&2
$sudo_cmd apt-get install -y freecad >&2
command -v freecadcmd
