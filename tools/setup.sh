#!/usr/bin/env bash
# One-shot, idempotent set-up: virtual env, pinned wheels, the CMake path fix,
# colcon build of mecant_msgs, editable installs of the Python packages.
# A second run skips everything that is up to date (stamp files in the venv).
#
#   MECANT_VENV   virtual env to use (default: <repo>/.venv)
#   ROS_DISTRO_PREFIX  an apt-installed ROS 2 (default /opt/ros/jazzy if present)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${MECANT_VENV:-$repo/.venv}"
ros_prefix="${ROS_DISTRO_PREFIX:-/opt/ros/jazzy}"
die() { echo "setup: $*" >&2; exit 1; }

# --- prerequisites, one line each -----------------------------------------
py="${PYTHON:-python3}"
command -v "$py" >/dev/null || die "no python3 found: install Python 3.11 or newer"
"$py" -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
  || die "python3 is $("$py" -V 2>&1); install Python 3.11 or newer (or set PYTHON=)"
"$py" -c 'import venv, ensurepip' 2>/dev/null \
  || die "python3 has no venv/ensurepip module: install python3-venv"
command -v cmake >/dev/null || die "no cmake: install cmake (apt-get install cmake)"
command -v c++ >/dev/null || command -v g++ >/dev/null \
  || die "no C++ compiler: install g++ (apt-get install g++)"

use_system_ros=0
if [ -f "$ros_prefix/setup.bash" ]; then use_system_ros=1; fi

# --- virtual env and wheels ------------------------------------------------
if [ ! -x "$venv/bin/python" ]; then
  echo "setup: creating virtual env $venv"
  if [ "$use_system_ros" = 1 ]; then
    "$py" -m venv --system-site-packages "$venv"
  else
    "$py" -m venv "$venv"
  fi
fi
reqs=("$repo/requirements.txt")
[ "$use_system_ros" = 1 ] || reqs+=("$repo/requirements-ros.txt")
want="$(cat "${reqs[@]}" | sha256sum | cut -c1-16)"
stamp="$venv/.mecant-requirements"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: installing pinned requirements (about a minute the first time)"
  args=(); for r in "${reqs[@]}"; do args+=(-r "$r"); done
  "$venv/bin/python" -m pip install -q --disable-pip-version-check "${args[@]}"
  echo "$want" > "$stamp"
fi

# --- the environment every later step and command uses -----------------------
# shellcheck source=tools/env.sh
set +u; source "$repo/tools/env.sh"; set -u

if [ "$use_system_ros" = 0 ]; then
  "$venv/bin/python" "$repo/tools/fix_cmake_paths.py" "$venv"
fi

# --- colcon build of mecant_msgs -----------------------------------------------
msgs="$repo/packages/mecant_msgs"
want="$(cat "$msgs"/CMakeLists.txt "$msgs"/package.xml "$msgs"/msg/* "$msgs"/srv/* | sha256sum | cut -c1-16)"
stamp="$repo/install/.mecant-msgs"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: colcon build mecant_msgs"
  mkdir -p "$repo/build"
  (cd "$repo" && colcon --log-base build/log build --base-paths packages/mecant_msgs \
     --build-base build --install-base install \
     --cmake-args "-DPython3_EXECUTABLE=$venv/bin/python" -DBUILD_TESTING=OFF \
     > "$repo/build/colcon.log" 2>&1) || { tail -40 "$repo/build/colcon.log" >&2; die "colcon build failed (full log: build/colcon.log)"; }
  echo "$want" > "$stamp"
  set +u; source "$repo/install/setup.bash"; set -u
fi

# --- editable installs of the Python packages -----------------------------------
want="$(cat "$repo"/packages/*/setup.py | sha256sum | cut -c1-16)"
stamp="$venv/.mecant-packages"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: editable install of the Python packages"
  for pkg in mecant_config mecant_leg_ctrl mecant_sim mecant_body_ctrl mecant_bringup; do
    "$venv/bin/python" -m pip install -q --disable-pip-version-check --no-deps \
      --no-build-isolation -e "$repo/packages/$pkg"
  done
  echo "$want" > "$stamp"
fi

# --- activating the venv gives the whole environment ------------------------------
# (ROS 2, mecant_msgs, the console scripts): `source .venv/bin/activate` is enough to
# use the packages, e.g. for your own tests with the mecant pytest plugin.
hook="source \"$repo/tools/env.sh\"   # mecant: ROS 2 and mecant_msgs"
grep -qF "$hook" "$venv/bin/activate" || echo "$hook" >> "$venv/bin/activate"
