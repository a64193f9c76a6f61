# Control voltages of one leg's three proportional valves (thesis 1.2.2).
# The leg controller writes the vertical valve first, the others 10 ms later.

float64 VOLTAGE_LIMIT=5.0       # |voltage| above this is rejected [V]

std_msgs/Header header          # stamp = time the command was computed
uint8 leg_id                    # 1 ... 6
float64[3] voltage              # valve voltages [V], order s_r, s_v, alpha; 0 V = closed
