#!/bin/sh
# Install exactly what armctl is missing: Debian packages from tools/deps/apt.txt,
# then the project venv .venv with tools/deps/requirements.txt and the editable
# armctl package. A stamp keyed on the requirement lists makes a second run a
# no-op (well under 5 s). Usage: tools/deps/install.sh [REPO_ROOT]
set -eu
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}
cd "$root"
deps=tools/deps
stamp=.venv/.deps-stamp
key=$(cat $deps/apt.txt $deps/requirements.txt tools/pyproject.toml pyproject.toml $deps/install.sh | sha256sum | cut -d' ' -f1)
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$key" ] && [ -x .venv/bin/python ]; then
    exit 0
fi

# 1. Debian packages: only the missing ones, apt-get update once first.
want=$(grep -v '^#' $deps/apt.txt | tr -s ' \n' ' ')
missing=""
for p in $want; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
# python3-venv only where this python3 cannot make a venv (Debian's own python3).
py=${PYTHON:-python3}
if [ ! -x .venv/bin/python ] && ! $py -c "import ensurepip, venv" >/dev/null 2>&1; then
    missing="$missing python3-venv"
fi
if [ -n "$missing" ]; then
    if [ "$(id -u)" -eq 0 ]; then SUDO=""
    elif command -v sudo >/dev/null 2>&1; then SUDO="sudo"
    else
        echo "deps: missing Debian packages:$missing" >&2
        echo "deps: not root and no sudo; install them as root, then run make again" >&2
        exit 1
    fi
    echo "deps: installing Debian packages:$missing"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends $missing
fi

# 2. The project venv, pinned packages, armctl and codegen (./pyproject.toml) editable.
if [ ! -x .venv/bin/python ]; then
    echo "deps: creating .venv with $($py --version)"
    $py -m venv .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -r $deps/requirements.txt
.venv/bin/python -m pip install -q --disable-pip-version-check --no-deps -e tools
.venv/bin/python -m pip install -q --disable-pip-version-check --no-deps -e .
echo "$key" > "$stamp"
echo "deps: ok"
