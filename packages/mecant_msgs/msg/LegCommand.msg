# What the body controller asks of one leg (thesis 4.3, 6.2).

uint8 MODE_IDLE=0               # valves closed, leg holds where it is
uint8 MODE_SUPPORT=1            # force-controlled support: all three actuators follow force
uint8 MODE_DECOMPOSED=2         # vertical force control, horizontal position control (6.2)
uint8 MODE_POSITION=3           # position control of the foot (baseline, lifted legs)
uint8 MODE_SWING=4              # a gait's swing: position control; touching the ground, horizontal force
                                # beyond friction_guard_ratio x the measured normal force is shed

std_msgs/Header header          # frame_id = "base_link"
uint8 leg_id                    # 1 ... 6; a command for another leg is rejected
uint8 mode                      # one of MODE_*
geometry_msgs/Vector3 force     # force of the ground on the foot, body frame [N] (support modes)
geometry_msgs/Point position    # foot position target, body frame [m] (position modes)
geometry_msgs/Vector3 velocity  # foot velocity relative to the body that the body's motion asks, body frame [m/s]
                                # (force-controlled actuators: the valves' speed feedforward; 0 for none)
