# Diagnostic of one leg force distribution (thesis 4.3, 6.1).

uint8 METHOD_PSEUDOINVERSE=0    # minimum norm over all 3N components (Eq. 34-38)
uint8 METHOD_TWO_PHASE=1        # horizontal, then vertical (Eq. 39-53, App. B, C)
uint8 METHOD_QP=2               # OSQP with unilateral, friction and actuator constraints

uint8 PLANE_BODY=0              # first phase in the body XY plane
uint8 PLANE_TERRAIN=1           # in the estimated terrain plane (Eq. 54-55)
uint8 PLANE_FORCE_NORMAL=2      # normal to the force reference (Eq. 56-57)

std_msgs/Header header          # frame_id = "base_link"
uint8 method                    # METHOD_*
uint8 plane                     # PLANE_* (two-phase only)
uint8[] leg_ids                 # supporting legs, same order as forces
geometry_msgs/Vector3[] forces  # force of the ground on each supporting foot, body frame [N]
geometry_msgs/Wrench wrench_reference   # the body force reference distributed [N, N m]
geometry_msgs/Wrench wrench_achieved    # sum of the leg forces and their r x F [N, N m]
bool feasible                   # no flag below raised after the corrections
bool upward_force               # some F_z below the minimum support force
bool actuator_limit             # some actuator force beyond Table 1
bool friction_exceeded          # some |F_t| / F_n above mu
bool change_support_set         # the gait should change the support set (6.1)
float64 operator_scale          # factor applied to the operator's share (1 = untouched)
float64 stability_margin        # distance of the centre of gravity to the support polygon edge [m]
float64 max_tangential_ratio    # slip risk: max over feet of |F_t| / F_n [-]
float64 compute_time            # wall time of the distribution [s]
