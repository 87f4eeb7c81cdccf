#!/usr/bin/env bash
# Test the ParaView filters (python/sphmoments/paraview/sphmoments_filters.py) in ParaView,
# headless, against the command line, and render screenshots of their output.
#
# Usage: python/tests_paraview/ci.sh [PACKAGE]
#
# PACKAGE (or $SPHMOMENTS_PYTHON_PACKAGE) is where the sphmoments Python package is installed:
# a virtual environment (its bin/python imports sphmoments) or a directory holding the
# `sphmoments` package directory. Only the package itself is put on ParaView's PYTHONPATH (a
# link in the work directory), so a venv's own NumPy never shadows the one ParaView's Python
# was built with. Default: $SPHMOMENTS_VENV, else target/python-venv (python/ci.sh's venv).
#
# Needs: pvpython (Debian: apt-get install -y paraview) and Xvfb (xvfb); the
# command line $SPHMOMENTS_BIN (default target/release/sphmoments, built with cargo when
# missing). Work directory: $SPH_PARAVIEW_OUT (default target/paraview-test); the screenshots
# are WORK/sph_classify_det_err.png and WORK/sph_classify_refine.png.
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$(date +%s)

for tool in pvpython Xvfb; do
    if ! command -v "$tool" > /dev/null; then
        echo "ci.sh: $tool not found (Debian: apt-get install -y paraview xvfb)" >&2
        exit 2
    fi
done

package="${1:-${SPHMOMENTS_PYTHON_PACKAGE:-${SPHMOMENTS_VENV:-target/python-venv}}}"
work="${SPH_PARAVIEW_OUT:-target/paraview-test}"
bin="${SPHMOMENTS_BIN:-target/release/sphmoments}"
rm -rf "$work"
mkdir -p "$work/pypath" "$work/pyfix"
work="$(cd "$work" && pwd)"

# the sphmoments package directory, alone on PYTHONPATH
if [ -x "$package/bin/python" ]; then
    pkgdir=$("$package/bin/python" -c 'import os, sphmoments; print(os.path.dirname(sphmoments.__file__))')
elif [ -f "$package/sphmoments/__init__.py" ]; then
    pkgdir="$(cd "$package/sphmoments" && pwd)"
else
    echo "ci.sh: $package is neither a venv with sphmoments installed nor a directory holding" \
        "the sphmoments package; give one as the argument or SPHMOMENTS_PYTHON_PACKAGE" >&2
    exit 2
fi
ln -s "$pkgdir" "$work/pypath/sphmoments"

# Debian 12's ParaView 5.11.0 imports inspect.getargspec, which Python 3.11 removed
cat > "$work/pyfix/sitecustomize.py" << 'EOF'
import inspect

inspect.getargspec = getattr(inspect, "getargspec", inspect.getfullargspec)
EOF
export PYTHONPATH="$work/pypath:$work/pyfix"

if [ ! -x "$bin" ]; then
    cargo build --release
fi
bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"
export SPHMOMENTS_BIN="$bin"

# a snapshot of the solver: the dam break at H/dx = 30, t = 0.4 s (fluid and walls in one file)
"$bin" run cases/dambreak_colagrossi_2d.toml --out "$work/run" --resolution 30 \
    --end-time 0.4 --output-interval 0.2 --no-figures
snapshot="$work/run/snapshot_0002.vtu"

QT_QPA_PLATFORM=offscreen pvpython python/tests_paraview/test_filters.py "$snapshot" "$work/cli"
# the plugin's directory on PV_PLUGIN_PATH: ParaView loads each of its .py files as a plugin
if ! PV_PLUGIN_PATH="$pkgdir/paraview" QT_QPA_PLATFORM=offscreen \
    pvpython python/tests_paraview/plugin_path.py > "$work/plugin_path.log" 2>&1 ||
    grep -q Traceback "$work/plugin_path.log"; then
    cat "$work/plugin_path.log" >&2
    echo "ci.sh: loading the plugin through PV_PLUGIN_PATH failed" >&2
    exit 1
fi
grep "^PV_PLUGIN_PATH" "$work/plugin_path.log"
# The screenshots: pvpython with offscreen render windows on an Xvfb server of its own, a
# child of this script. `-noreset`: without it the server resets whenever its last client
# disconnects, and a connection made during the reset is refused (EAGAIN or ECONNRESET); ParaView
# opens and closes X connections while it probes OpenGL and creates views, so one of them
# failed now and then ("bad X server connection"), the flakiness that xvfb-run (which passes no
# -noreset) showed. Xvfb picks a free display and writes its number to the -displayfd pipe only
# once it accepts connections, so nothing connects too early.
xvfb_pid=""
stop_xvfb() {
    if [ -n "$xvfb_pid" ]; then
        kill "$xvfb_pid" 2> /dev/null || true
        wait "$xvfb_pid" 2> /dev/null || true
        xvfb_pid=""
    fi
}
trap stop_xvfb EXIT
rm -f "$work/xvfb.fd"
mkfifo "$work/xvfb.fd"
Xvfb -displayfd 4 -noreset -nolisten tcp -screen 0 1600x1200x24 4> "$work/xvfb.fd" \
    2> "$work/xvfb.log" &
xvfb_pid=$!
display=""
read -r -t 30 display < "$work/xvfb.fd" || true
if [ -z "$display" ]; then
    cat "$work/xvfb.log" >&2
    echo "ci.sh: Xvfb did not start" >&2
    exit 1
fi
if ! DISPLAY=":$display" pvpython --force-offscreen-rendering python/tests_paraview/render.py \
    "$snapshot" "$work/sph_classify_det_err.png" "$work/sph_classify_refine.png" \
    > "$work/render.log" 2>&1; then
    cat "$work/render.log" "$work/xvfb.log" >&2
    echo "ci.sh: rendering failed" >&2
    exit 1
fi
stop_xvfb
grep -v '^ *[0-9]* *0x' "$work/render.log" | grep -v '^$' || true

echo "python/tests_paraview/ci.sh: done in $(( $(date +%s) - start )) s;" \
    "screenshots $work/sph_classify_det_err.png, $work/sph_classify_refine.png"
