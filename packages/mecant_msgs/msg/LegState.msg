# What one leg controller reports each servo cycle (40 ms).

uint8 FAULT_NONE=0
uint8 FAULT_STALE_SENSORS=1     # sensor stream older than two servo intervals: valves closed
uint8 FAULT_STALE_COMMAND=2     # command stream older than two servo intervals: valves closed
uint8 FAULT_BAD_INPUT=3         # NaN / out-of-range sensor or command rejected
uint8 FAULT_UNREACHABLE=4       # position target outside the working volume

std_msgs/Header header          # frame_id = "base_link"
uint8 leg_id                    # 1 ... 6
uint8 mode                      # LegCommand.MODE_* in force
geometry_msgs/Point foot_position   # foot position in the body frame [m]
geometry_msgs/Vector3 foot_force    # estimated force of the ground on the foot, body frame [N]
float64[3] actuator_force       # estimated actuator forces F_r [N], F_v [N], T_r [N m] (Eq. 72)
float64[3] joint_position       # s_r [m], s_v [m], alpha [rad]
bool contact                    # ground contact detected
bool[3] saturated               # valve command at its limit, per actuator
bool end_of_stroke_near         # an actuator is near its end stop: the gait should lift this leg
uint8 fault                     # FAULT_*
