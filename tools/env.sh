# Source this file to get the project's environment in a shell:
#   source tools/env.sh
# (virtual env, ROS 2 from /opt/ros/jazzy or from the wheels, mecant_msgs).
_repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
_venv="${MECANT_VENV:-$_repo/.venv}"
_ros="${ROS_DISTRO_PREFIX:-/opt/ros/jazzy}"
if [ -f "$_ros/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_ros/setup.bash"
else
  export AMENT_PREFIX_PATH="$_venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export CMAKE_PREFIX_PATH="$_venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
fi
export VIRTUAL_ENV="$_venv"
export PATH="$_venv/bin:$PATH"
# the nodes' console scripts sit where `ros2 run` looks for them (lib/<package>/)
for _d in "$_venv"/lib/mecant_*; do
  [ -d "$_d" ] && PATH="$_d:$PATH"
done
unset _d
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
if [ -f "$_repo/install/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_repo/install/setup.bash"
fi
unset _repo _venv _ros
