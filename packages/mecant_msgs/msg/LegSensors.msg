# Raw sensor readings of one pantograph leg, as the real machine's leg
# computer saw them (thesis 1.2.2): potentiometers and pressure sensors only.
# Actuator order everywhere (App. A, Eq. 15): 0 radial piston s_r,
# 1 vertical piston s_v, 2 rotation alpha.

std_msgs/Header header          # stamp = sample time (sim time); frame_id = "leg_N"
uint8 leg_id                    # 1 front-left ... 6 rear-right (DESIGN §3)
float64[3] position             # actuator positions: s_r [m], s_v [m], alpha [rad]
float64[3] velocity             # actuator velocities: [m/s], [m/s], [rad/s]
float64[3] pressure_a           # piston-side (A) chamber pressure [Pa]; rotary: port A
float64[3] pressure_b           # rod-side (B) chamber pressure [Pa]; rotary: port B
float64 supply_pressure         # pump line pressure at the leg [Pa]
