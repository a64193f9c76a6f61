# Body controller state (thesis 4.1).

uint8 MODE_STAND=0              # hold altitude and attitude, no operator motion
uint8 MODE_MOTION=1             # force-based body motion from velocity references
uint8 MODE_UTILITY=2            # utility force from the joystick (3.2, 4.2)
uint8 MODE_WALK=3               # locomotion (Ch. 6)

uint8 RULE_IDLE=0               # rule controller checking the error (4.1.3)
uint8 RULE_ACCELERATING=1       # correcting force or torque active
uint8 RULE_BRAKING=2            # braking force active

std_msgs/Header header          # frame_id = "base_link"
uint8 mode                      # MODE_*
float64 altitude                # estimated altitude above the support plane (feet plus their noticed sinkage) [m]
float64 altitude_reference      # [m]
float64 roll                    # filtered attitude about x [rad]
float64 pitch                   # filtered attitude about y [rad]
uint8[3] rule_state             # RULE_* for altitude, roll, pitch
uint8[] support_legs            # legs in the support set
bool deadman                    # enable button held
