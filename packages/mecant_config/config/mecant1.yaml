# MECANT I — the one source of truth for the machine's parameters.
# Loaded as ROS 2 parameters by every node (`--ros-args --params-file`, or
# parameter_overrides in-process) and by `mecant_config.params.load()` for
# tests and scripts. Ranges and descriptions: mecant_config/params.py.
# Sources: thesis section / table / figure, or "est." with the reasoning.
/**:
  ros__parameters:
    machine:
      mass: 1223.0                 # [kg] 12 kN weight in List 1 / Fig. 21-29 (1.2: "slightly above 1000 kg")
      gravity: 9.81                # [m/s^2]
      inertia: [255.0, 824.0, 1028.0]   # [kg m^2] Ixx Iyy Izz. est.: box 2.8 x 1.5 x 0.5 m of the body mass; off-diagonal ~0 (Eq. 7)
      cg_offset: [0.0, 0.0, 0.0]   # [m] p_cg in the body frame (Eq. 14). est.: symmetric machine
      belly_altitude: 0.40         # [m] body origin above the floor when lying on it (6.2)
      nominal_altitude: 0.61       # [m] middle of the CWV, List 1 (z = -0.61)
      # Hip (leg frame origin) of legs 1..6 in the body frame, x y z per leg [m].
      # Leg frames are translated body frames (4.3: "translation and renaming").
      # est.: hips over the List 1 foot x positions, 0.45 m off the centre line.
      hip_positions: [0.715, 0.45, 0.0,   0.715, -0.45, 0.0,
                      0.0,   0.45, 0.0,   0.0,   -0.45, 0.0,
                     -0.715, 0.45, 0.0,  -0.715, -0.45, 0.0]
      # Nominal foot positions = middle of the CWV (List 1), body frame [m].
      nominal_feet: [0.715, 1.2115, -0.61,   0.715, -1.2115, -0.61,
                     0.0,   1.2115, -0.61,   0.0,   -1.2115, -0.61,
                    -0.715, 1.2115, -0.61,  -0.715, -1.2115, -0.61]
      body_size: [2.6, 1.0, 0.6]    # [m] length, width, height of the body box. est. (Fig. 1 photo: ~1 m wide trunk)
    leg:
      k_r: 5.0                     # [-] horizontal magnification (1.2.1, App. A)
      k_v: -4.0                    # [-] vertical magnification, negative: ankle goes down as piston goes up (App. A)
      r0: 0.0                      # [m] App. A: MECANT I's ankle reaches the Z axis
      h0: -0.25                    # [m] p_z at s_v = 0. est.: foot 0.25 m below the hip fully raised
      s_r_range: [0.02, 0.30]      # [m] radial piston stroke. est.: foot 0.1 .. 1.5 m from the hip axis
      s_v_range: [0.0, 0.25]       # [m] vertical piston stroke. est.: foot 0.25 .. 1.25 m below the hip
      alpha_half_range: 0.7        # [rad] rotation either side of the leg's outward direction. est.
      end_of_stroke_margin: 0.02   # [m] "end of stroke near" when a piston is this close to a stop
      foot_radius: 0.10            # [m] spherical "shoe" (1.2.1). est.
      mass: 60.0                   # [kg] moving leg mass. est.: small against the body (4.1.1)
    hydraulics:
      # Actuator model of 5.1.1 (mecant_sim.hydraulics). Index order of every
      # 3-list: horizontal (radial) piston, vertical piston, rotary actuator.
      supply_pressure: 26.5e+6      # [Pa] external supply 265 bar (1.2); pump compensator setting
      max_pressure: 3.2e+7          # [Pa] chamber relief: hose/cylinder rating. est. (1.2: 295 bar engine supply + margin)
      # Effective areas; the a-chamber pushes +s. Table 1 at 260 bar: Hor+ 16 000 N,
      # Hor- 10 800 N, Ver+ 22 800 N (carrying = rod side, 1.2.1), Rot 421 N m.
      area_a: [6.154e-4, 8.769e-4]     # [m^2] horizontal, vertical (= F/260 bar)
      area_b: [4.154e-4, 1.315e-3]     # [m^2] horizontal (Hor-); vertical piston side, est. rod ratio 1.5
      rot_displacement: 1.619e-5   # [m^3/rad] 421 N m / 260 bar, symmetric motor (1.2.1)
      bulk_modulus: 1.4e+9          # [Pa] mineral oil (Watton 1989)
      hose_volume: 4.0e-4          # [m^3] per chamber, hose + pipe. est.: 3 m of 13 mm hose
      hose_compliance: [2.0e-12, 2.0e-12, 2.0e-13]  # [m^3/Pa] dV_hose of Eq. 65-68 per chamber: radial, vertical, rotary.
                                   # Cylinders calibrated between Fig. 44 (open-loop +30 mV: ~4 s, ours 2.5 s) and
                                   # Fig. 65 (100 ms): docs/HYDRAULICS.md. Rotary est.: the expansion of 3 m of 1/2" hose
                                   # (~0.7 cm^3/m per 100 bar); the cylinders' lumped value on its 16 cm^3/rad would store
                                   # 0.25 rad of oil at 20 bar (a leg swinging on a 0.3 Hz spring, no yaw stiffness)
      valve_gain: [0.8e-8, 2.2e-8, 1.2e-9]  # [m^3/s/(V sqrt(Pa))] k_f. Calibrated: ~300 mm/s unloaded piston at 5 V (5.3.5); rotary ~1 rad/s
      valve_deadzone: 0.02         # [V] est.: "a couple of per cent" equilibrium voltage (5.1.1)
      valve_underlap: 0.0875       # [V] null underlap. Calibrated: a blocked port swings 0 -> supply within 150 mV, 3 % of the 5 V control voltage (1.2.2, Fig. 35)
      leakage: 0.0                 # [m^3/s/Pa] c_v of Eq. 69; zero as in the thesis's simulation (5.1.2)
      vapour_pressure: -0.95e+5     # [Pa] gauge; cavitation floor (Fig. 42)
      coulomb_friction: [200.0, 200.0, 8.0]   # [N, N, N m] sliding friction F_co (Eq. 62). est. below stiction
      stiction_friction: [250.0, 250.0, 10.0] # [N, N, N m] breakaway force: ~250 N (Fig. 44)
      viscous_friction: [2000.0, 2000.0, 50.0] # [N/(m/s), N/(m/s), N m/(rad/s)] b_v: Fig. 40-42 simulation (5.1.2)
      stiction_velocity: 0.001     # [m/s] below this a piston sticks (Karnopp model)
      piston_mass: [15.0, 15.0, 2.0]  # [kg, kg, kg m^2] moving piston + linkage reduced to the piston. est.
      leg_stiffness: [2.3e+6, 2.3e+6, 3.0e+4] # [N/m, N/m, N m/rad] k_leg of Fig. 38 in piston units. est.: Fig. 61 gives 2.3e5 for leg + lifted pedestal + controller; the leg alone is taken 10x stiffer
      leg_damping: [3000.0, 3000.0, 40.0]     # [N/(m/s), ..., N m/(rad/s)] structural damping parallel to k_leg. est.
      pump_flow: 1.0e-3            # [m^3/s] 60 l/min. est.: body lift speed pump-limited (Figs. 9-10)
      pump_band: 1.0e+6            # [Pa] pressure-compensator band: full flow this far below the setting. est.
      accumulator_volume: 4.0e-3   # [m^3] gas volume at supply pressure. est.
      da_bits: 12                  # 12-bit DA converter, +-5 V: 2.44 mV steps (1.2.2)
      voltage_limit: 5.0           # [V] (1.2.2)
    test_leg:
      # The test leg of 1.2.1 (Fig. 6), on which the thesis developed the force control and ran
      # Figs. 43-61 and 66-72: the same valves and friction as MECANT I's (hydraulics.*), a
      # 120 bar supply, the smaller actuators of Table 1's third column and its own PI tuning.
      # Each value here replaces hydraulics.X or leg_control.X on the bench (mecant_config.params.test_leg).
      supply_pressure: 12.0e+6      # [Pa] 120 bar (1.2.1, Table 1)
      area_a: [6.167e-4, 3.0e-4]    # [m^2] Hor+ 7 400 N, Ver+ 3 600 N at 120 bar (Table 1)
      area_b: [3.0e-4, 6.167e-4]    # [m^2] Hor- 3 600 N; vertical piston side: "similar vertical and horizontal actuators" (1.2.1)
      rot_displacement: 1.2e-5      # [m^3/rad] 144 N m / 120 bar (Table 1)
      hose_compliance: [5.5e-12, 5.5e-12, 2.0e-13]  # [m^3/Pa] cylinders calibrated: Fig. 44's ~4 s open-loop rise (a 120 bar
                                    # hose, softer than the machine's); rotary as the machine's
      pi_p_gain: 1.11e-3            # [V/N] MECANT I's P in pressure terms: leg_control.pi_p_gain x 8.769/3.0 (carrying areas)
      pi_table_gain: [4.40e-4, 2.48e-4, 2.48e-4, 2.48e-4, 2.48e-4, 2.48e-4]  # [V/(N s)] Fig. 52, written by scripts/tune_pi.py (Eq. 73)
    leg_control:
      servo_period: 0.04           # [s] 40 ms servo interval (1.2.2)
      controller: "pi"             # pi | compliance | fuzzy | hybrid (5.3)
      # Per-axis scale of force-domain parameters (gains, friction classes):
      # horizontal, vertical, rotary; vertical = 1 (the thesis tuned the vertical actuator, 5.4.1).
      axis_scale: [1.0, 1.0, 0.02]
      # The rotaries carry the body's x force: their force loop's lag is in the velocity feedback's loop
      # (docs/CLOSED_LOOP.md, Margins).
      pi_p_gain: 3.80e-4            # [V/N] constant small P (5.3.2)
      # I-gain table over |force reference| (Fig. 52), written by scripts/tune_pi.py (Eq. 73)
      pi_table_force: [0.0, 1000.0, 3000.0, 6000.0, 12000.0, 20000.0]   # [N]
      pi_table_gain: [9.49e-4, 1.15e-3, 7.83e-4, 2.48e-4, 7.83e-5, 7.83e-5]  # [V/(N s)]
      pi_reschedule: 0.10          # re-schedule the I-gain when the reference changes by more than 10 % (5.3.2)
      pi_integral_limit: 2.0       # [V] clamp of the integral term (5.3.2, Fig. 62-63)
      # Dead-time predictor (force_control.DeadTimePredictor): the PI closes on the estimate plus what
      # the voltages of the last transport.sensor_delay + valve_delay add, at Eq. 70's rate K_fm.
      # 0.3 of the small-signal rate of a blocked actuator on rigid ground (horizontal, vertical, rotary:
      # 2.7e4, 1.4e5, ~500): a softer support, or a lightly loaded foot that lifts off as its force
      # falls, is not over-predicted: at half the blocked rate walk_turn's lightly loaded feet hop at
      # 6 Hz with 20 ms per hop; the lower the rate, the less gain margin the four-leg roll loop keeps
      # (scripts/leg_delay_bench.py, scripts/identify_loops.py, docs/CLOSED_LOOP.md)
      predictor_rate: [8.4e+3, 4.2e+4, 150.0]   # [N/(V s), N/(V s), N m/(V s)]
      compliance_p: 4.0e-6         # [m/N] 0.0040 mm/N (5.3.1, Fig. 48)
      compliance_i: 2.0e-6         # [m/N per servo cycle] 0.0020 mm/N (5.3.1)
      compliance_filter: 0.885     # weight of the previous correction (5.3.1, Fig. 49)
      # Fuzzy controller (5.3.3): one value per force class small / medium / large
      fuzzy_force_classes: [1100.0, 3600.0]      # [N] upper limits of small, medium (Table 3 classes)
      fuzzy_error_gain: [1.0e-3, 5.0e-4, 3.0e-4] # [1/N] error -> membership argument
      fuzzy_rate_gain: [1.0e-4, 5.0e-5, 3.0e-5]  # [s/N] rate -> membership argument
      fuzzy_output_gain: [0.15, 0.2, 0.25]       # [V] relative output -> voltage increment
      fuzzy_c: 0.5                 # C of Fig. 55: largest |relative output| in the zero class
      fuzzy_w: 1.0                 # W of Fig. 55: relative width of the output area
      hybrid_force_gain: 3.0e-4    # [V/N] K_f of Eq. 76
      hybrid_position_gain: 20.0   # [V/m] K_p of Eq. 76
      friction_feedforward: false  # per-actuator friction feedforward (5.4), off on the machine as on the thesis's ("friction
                                   # compensation for the body instead of all axes gave more stable control results",
                                   # 5.4; body_control.k_fric, Eq. 21): with Table 3 on every leg the altitude loop keeps
                                   # PM 37 deg / GM 6.3 dB (without: 60 deg / 14.7 dB, scripts/identify_loops.py). The bench turns it on
      ff_duration: 0.36            # [s] duration of the static compensation (5.4.1)
      # Table 3 (vertical actuator of the test leg): classes of the new |reference|,
      # a change limit, and compensation [N] for (decrease, increase) of |F|,
      # for small changes then large changes, row per class.
      ff_force_classes: [260.0, 1100.0, 2100.0, 3600.0]   # [N]
      ff_change_limit: 450.0       # [N]
      ff_small_change: [-200.0, 225.0, -225.0, 225.0, -250.0, 225.0, 200.0, 325.0]  # [N]
      ff_large_change: [-175.0, -600.0, -225.0, 250.0, -275.0, 275.0, -275.0, 600.0]  # [N]
      # Fig. 73 curve: Coulomb + viscous, 15 % below the identified friction (5.4.2)
      ff_coulomb: [170.0, 170.0, 6.8]           # [N, N, N m]
      ff_viscous: [1700.0, 1700.0, 42.0]        # [N/(m/s), N/(m/s), N m/(rad/s)]
      ff_speed_threshold: 0.02     # [m/s] (rotary: rad/s) speeds below are "at rest" (static case)
      speed_filter: 0.5            # weight of the new sample in the exponential speed filter (5.4.2)
      contact_force: 600.0         # [N] vertical actuator force that means ground contact (off below half). est.: Fig. 51
                                   # suggests ~1000 N; 600 sees a foot landing on soft soil, where the force rises slowly,
                                   # sooner (max F_t/F_n 0.40 -> 0.32 over three walk_soft seeds); a leg 0.2 s or more in the
                                   # air reads at most 213 N
      position_gain: [20.0, 100.0, 4.0]    # [V/m, V/m, V/rad] position loops of decomposed support and of a leg holding (IDLE). est.: radial and rotary soft enough not to make the body sway (40 ms servo)
      position_damping: [70.0, 0.0, 10.0]  # [V/(m/s), V/(m/s), V/(rad/s)] piston-speed damping of the decomposed (6.2) position loops: without it the body swings on the decomposed legs (0.5 Hz, +-0.5 m). est.: rotary 60 limit-cycles its ~1 Hz oil mode, 5 or 15 raised the slip; radial 100 alternated its valve every servo cycle (+-1 V, the foot's thrust +-50 N about its mean: decomposed max F_t/F_n over eight 60 s offline seeds, flat 0.41 -> 0.31, soft 0.37 -> 0.34), 200 chattered it outright
      swing_damping: [0.0, 0.0, 0.0]       # [V/(m/s), V/(m/s), V/(rad/s)] position mode: speed error damping. est.: none; the
                                           # pressure feedback below damps. At 10 the rotary reference's stop at the end of a
                                           # transfer the actuator lags (5 V, ~0.7 rad/s against the reference's 1) braked at -5 V,
                                           # and the leg sprang back off its oil as it landed: walk_soft max F_t/F_n with full
                                           # force control 0.23-0.40 -> 0.17-0.19 (graph, seeds 0-3), walk_flat faster
      swing_gain: [40.0, 100.0, 4.0]       # [V/m, V/m, V/rad] position mode (swing, placement, the baseline). est.: the rotary
                                           # soft (its feedforward moves it): a leg on the rotary's oil spring rings at ~1 Hz
      position_feedforward: [0.0, 0.0, 3.5]   # [V/(m/s), V/(m/s), V/(rad/s)] position loops (position mode, decomposed): voltage per
                                           # reference speed, about the inverse of the unloaded speed (rotary 1.64 rad/s at 5 V)
      support_feedforward: [0.0, 8.9, 0.0]  # [V/(m/s), V/(m/s), V/(rad/s)] force-controlled actuators: voltage per actuator speed
                                           # the commanded foot velocity asks (LegCommand.velocity: the altitude target's ramp).
                                           # The loaded vertical valve's inverse speed, k_f sqrt(200 bar) / area_a = 0.11 m/s per V:
                                           # the PI then makes force, not the motion (force rate K_fm (u - v/g), Eq. 70 on a moving leg)
      swing_pressure_feedback: [0.0, 0.0, 0.015]  # [V/N, V/N, V/(N m)] position mode: transient pressure feedback (actuator force
                                           # minus its low-pass), the classic damping of a valve-driven inertia on oil. est.:
                                           # in a gain scan it about halved the foot's speed 0.1-0.4 s after a transfer
      swing_pressure_time: 1.0             # [s] low-pass of that feedback (and of hold_pressure_feedback's)
      hold_pressure_feedback: [0.0, 1.0e-4, 0.0]  # [V/N, V/N, V/(N m)] a leg holding its joints (IDLE, a lost body
                                           # controller): the same damping on the loaded vertical cylinder. est.: the standing
                                           # machine with every leg holding (offline, commands frozen at 8 s): without it the
                                           # body limit-cycles +-120 mm at ~2 Hz on the cylinders' oil; 0.5e-4..2e-4 hold it
                                           # within 5 mm (test_faults.py, lost body controller)
      friction_guard_ratio: 0.05           # [-] decomposed (6.2): the horizontal/normal foot force its radial and rotary loops
                                           # hold at most; the excess (and the thrust a changing normal force no longer holds)
                                           # is fed back (LegController._friction_guard). est.: 0.25 -> 0.05 took the offline
                                           # walk_flat max F_t/F_n from 0.62 to 0.30 (four seeds). A swing (LegCommand.MODE_SWING)
                                           # touching down holds the same against its measured normal force
      friction_guard_gain: [2.0e-3, 0.0, 0.02]  # [V/N, V/N, V/(N m)] voltage per actuator force of that error. est.: 5e-3 on
                                           # the radial rang (+-300 N lateral) after touch-downs on the graph's delays
      position_speed: [0.2, 0.2, 1.0]      # [m/s, m/s, rad/s] rate limit of position references (bumpless). est.: the rotary
                                           # valve's ~1 rad/s; a 0.45 m step of a middle foot turns its leg ~0.6 rad
      position_braking: [1000.0, 1000.0, 1000.0]  # [m/s^2, m/s^2, rad/s^2] a reference lagging its goal closes on it at most
                                           # this deceleration (LegController._position_loop); 1000: off. est.: with the old swing
                                           # damping 1.0 on the rotary halved walk_soft's max F_t/F_n but cost flat speed; without
                                           # it no speed lost; graph walk_soft decomposed 0.23-0.46 -> 0.18-0.33 (eight seeds), but
                                           # two belly contacts in one comparison run (docs/WALKING.md, Known problems 1)
    body_control:
      period: 0.033                # [s] body force loop (4.4)
      rule_period: 0.16            # [s] altitude/attitude rules (4.1.3)
      stale_leg_timeout: 0.08      # [s] two servo intervals: a leg state older than this leaves the support
      accel_filter: 0.3            # [-] first-order exponential filter weight on new accelerations (Eq. 17)
      odometry_filter: 0.3         # [-] ... on a new odometry speed of the supporting feet (the velocity feedback's)
      accelerometer_fusion: true   # between odometry speeds the filter integrates the IMU's horizontal acceleration
      k_fric: 500.0                # [N/(m/s)] general friction compensation (Eq. 21, 2.4: ~200 N at walking speed)
      max_speed: [0.3, 0.2, 0.1]   # [m/s] joystick full scale vx, vy, vz
      max_rate: [0.1, 0.1, 0.2]    # [rad/s] joystick full scale wx, wy, wz
      joy_timeout: 0.25            # [s] no /joy for this long = dead-man released (joy_node repeats at 20 Hz)
      workspace_horizon: 1.0       # [s] motion mode (feet fixed): the body slows when a supporting foot is this close
                                   # (in time) to the edge of its CWV (gait.cwv_radius) and stops at the edge
      stop_time: 0.25              # [s] dead-man released: velocity references to zero in this time, so they are zero
                                   # at most joy_timeout + stop_time = 0.5 s after the last /joy (diff_drive_controller's 0.5 s)
      utility_fc: 500.0            # [N] constant component F_c of the utility force (Eq. 9-11)
      utility_fmax: 4000.0         # [N] F_pmax (Eq. 9-11)
      utility_point: [1.3, 0.0, 0.0]  # [m] attachment point r_u of the utility force (Eq. 25)
      utility_ramp: 0.2            # [s] dead-man release ramps the utility force to zero in this time
      altitude_range: [0.40, 0.90] # [m] allowed altitude references
      # Rule-based altitude / attitude controllers (4.1.3): 14 parameters each,
      # one set per number of supporting legs (6, 5, and 3-4).
      # [dead_zone, accel_pos, accel_neg, high_extra, high_level, braking_distance,
      #  brake_speed, brake_force, brake_steps, brake_steps_short, large_speed,
      #  large_brake_gain, saturation_slope, oscillation_window]
      # The rules are the thesis's coarse correction; the spring-damper terms
      # below (every body cycle) do the fine work: with the 160 ms rule period,
      # the 40 ms leg servo and the ~80 ms force response, rules strong enough
      # to act alone (Fig. 9-10: +3000 N lift, -4200 N brake) limit-cycle at
      # +-40 mm and +-2.5 deg on our machine (docs/CLOSED_LOOP.md), so the six-leg
      # sets' forces are a third of Fig. 9-10's. est., tuned with scripts/run_scenario.py --set.
      # Altitude in m / N: the five-leg set in proportion to the supporting legs; the four-leg set half
      # of that, since fewer legs have less friction to damp the body (4.1.3: the four-leg runs were
      # worse, "caused by the reduced sum of the total friction"; in proportion, 667 N, the four-leg
      # altitude loop has PM 41 deg: docs/CLOSED_LOOP.md, Margins). The brake is a quarter of the
      # acceleration ("braking forces need to be much smaller than accelerating forces"; at half of
      # it the brake, 160 ms late, costs the six-leg altitude loop 9 dB of gain margin).
      rules_altitude_6: [0.015, 1000.0, 700.0, 150.0, 0.75, 0.04, 0.02, 250.0, 4.0, 2.0, 0.15, 1.5, 0.0, 3.0]
      rules_altitude_5: [0.015, 833.0, 583.0, 125.0, 0.75, 0.04, 0.02, 208.0, 4.0, 2.0, 0.15, 1.5, 0.0, 3.0]
      rules_altitude_4: [0.015, 333.0, 233.0, 50.0, 0.75, 0.04, 0.02, 83.0, 4.0, 2.0, 0.15, 1.5, 0.0, 3.0]
      # Attitude in rad / N m: dead zone 0.5 deg; Fig. 19 slope and limit. Four legs: half of the
      # 1 680 N m the six- and five-leg sets' trend gives, for the same reason (with 1 680 N m the
      # four-leg pitch loop keeps GM 6.6 dB at 20 ms per hop, as with 840).
      rules_attitude_6: [0.0087, 1500.0, 1500.0, 0.0, 0.75, 0.015, 0.02, 500.0, 3.0, 2.0, 0.15, 2.0, 50000.0, 3.0]
      rules_attitude_5: [0.0087, 1575.0, 1575.0, 0.0, 0.75, 0.015, 0.02, 530.0, 3.0, 2.0, 0.15, 2.0, 52500.0, 3.0]
      rules_attitude_4: [0.0087, 840.0, 840.0, 0.0, 0.75, 0.015, 0.02, 280.0, 3.0, 2.0, 0.15, 2.0, 28000.0, 3.0]
      ground_search_force: 500.0  # [N] foot force ordered to a healthy leg without contact: it moves down (5.3.5)
      # The posture loops' stiffness and damping, added to the rules every body cycle: chosen on the
      # standing machine's identified plant for gain and phase margins (scripts/identify_loops.py,
      # docs/CLOSED_LOOP.md "Margins"); the legs' force loops already damp the body, and more damping
      # on the lagged rate estimates cost margin (altitude 15 000 / roll 7 500: 5 dB, 1 dB on four legs).
      altitude_damping: 3000.0    # [N/(m/s)] rate damping of the altitude (its filtered finite difference)
      attitude_damping: [1000.0, 2500.0]  # [N m/(rad/s)] roll, pitch rate damping from the gyro
      altitude_stiffness: 50000.0 # [N/m] altitude error stiffness
      attitude_stiffness: [200000.0, 49000.0]  # [N m/rad] roll, pitch error stiffness (pitch: --design over
                                  # six and four legs at 0 and 20 ms per hop)
      # On four supporting legs (the least margin): the roll --design chose over the four-leg plants at
      # 0 and 20 ms per hop identified with the five- and six-leg pair (147.5 kN m/rad, 1.078 kN m s/rad).
      # The 20 ms walks are near their limits: less damping or more stiffness fails a cell
      # (docs/CLOSED_LOOP.md, Margins). The pitch as on five and six.
      attitude_damping_4: [1080.0, 2500.0]
      attitude_stiffness_4: [150000.0, 49000.0]
      sinkage_limit: 0.3          # [m] the force schemes hold the altitude over the surface where the feet landed,
                                  # not over the feet sunk since (body_ctrl sinkage.py); at most this per foot.
                                  # 0 = over the feet (4.1.3): on walk_soft the body went down with them
      sinkage_deadband: 0.03       # [m] ... less this: on walk_flat the estimate read up to 0.017 (attitude lag, load noise)
      support_ramp_time: 0.3      # [s] a leg leaving the support is unloaded linearly over this time (4.4). est.
      support_thrust_exponent: 2.0  # [-] ... its horizontal force as w**this of the ramp's share w (controller._ramp):
                                  # thrust before weight. walk_flat's max F_t/F_n at 10 ms per hop, seeds 0-2:
                                  # 0.27/0.25/0.20; with 1, 0.22/0.23/0.23 (docs/CLOSED_LOOP.md)
      lift_height: 0.10           # [m] a lifted leg is raised this much above where it left the ground. est.
      attitude_fusion_time: 2.0   # [s] gyro + inclinometer complementary filter; 0 = inclinometer only (thesis)
      leg_mode: "support"         # support: all three actuators force-controlled (4.3); decomposed: vertical force,
                                  # horizontal position held where each foot landed (6.2); position: the baseline,
                                  # every actuator position-controlled (feet at the altitude reference)
      decomposed_admittance: 3.0e-4  # [m/(N s)] decomposed (6.2): a horizontal place moves this fast per newton of its
                                  # leg's thrust beyond its share (the legs' internal force). est.: 1e-3 went
                                  # unstable with the graph's message delays (28 deg of pitch)
      thrust_filter: 0.3          # [-] decomposed (6.2): weight of a new measured horizontal foot force in its filter
      velocity_gain: 6000.0       # [N/(m/s)] body velocity feedback (odometry and accelerometer), motion/walk. est.
      velocity_integral_gain: 4000.0  # [N/m] ... plus the integral of its error, walk mode: the losses Eq. 21 does not meet (4.1.4).
                                  # est.: with the 1 223 kg body and the P gain, damping ratio 1.4
      velocity_integral_limit: 1000.0  # [N] clamp of that integral's force
      velocity_predictor: false   # true: behind transport delay the P term closes on the velocity plus what its forces
                                  # of the loop's round trip (command, valve, sensor, state hops) add to it, F dt / mass;
                                  # margins at 20 ms met, walking no better (docs/CLOSED_LOOP.md, Margins)
      yaw_rate_gain: 3000.0       # [N m/(rad/s)] yaw rate feedback from the gyro, motion/walk. est.
      stabilising_gain: 5000.0     # [N/m] stabilising force towards the support polygon centre (4.3)
      stabilising_max: 1500.0      # [N] its cap
    gait:
      # Walking (6.1, 1.1.4; Halme et al. 1993). est. unless noted.
      kind: "free"                 # free | tripod | wave
      cwv_radius: 0.28             # [m] constrained working volume of each foot: a cylinder about machine.nominal_feet
                                   #     (feet 0.715 m apart along a side: two radii must fit between them)
      swing_time: 1.2              # [s] lift + transfer + place. est.: the transfer (60 % of it) turns a leg ~0.45 rad; the
                                   #     rotary axis (~1 Hz on its oil) settles before touch-down only if it takes 0.7 s
      transfer_turn_rate: 1.0      # [rad/s] a transfer that turns its leg faster than this on average (over the 60 % of
                                   #     the swing it takes) makes the swing longer (gait.Gait.swing_time). est.: the
                                   #     rotary reference rate limit; 0.8 stretched steady 0.6 m strides too (flat 0.094 m/s)
      step_height: 0.12            # [m] clearance above the higher of lift-off and landing
      search_speed: 0.25           # [m/s] a foot that has not found the ground keeps going down this fast (from where
                                   # placing left it: gait.Swing.follow). est.: at 0.15 offline walk_flat went 0.088-0.098
                                   # m/s against 0.103 and its max F_t/F_n 0.22 against 0.16 (four seeds)
      search_depth: 0.30           # [m] ... at most this far below the expected ground (walk_hole: 0.15 m hole)
      duty_horizon: 1.5            # [s] free gait: a support leg this close (in time) to its CWV boundary steps;
                                   #     below the duty time a step leaves ((1 + placement) r / v = 5.3 s at 0.1 m/s)
      load_reserve: 0.15           # [-] a step is taken only if the legs that stay can carry 1.15 x the weight:
                                   #     actuator force left for the attitude corrections (4.3). est.
      placement: 0.9               # [-] landing point ahead of the CWV centre, fraction of the radius
      step_patience: 0.0           # [s] a step whose leg the others cannot yet relieve waits this long, the leg
                                   #     at its share, before it is called off (4.3); 0: at once (docs/WALKING.md)
    distribution:
      method: "two_phase"          # pseudoinverse | two_phase | qp
      plane: "force_normal"        # body | terrain | force_normal (4.3.1)
      mu: 0.5                      # [-] friction coefficient of the QP friction pyramid. est.: forest soil
      min_normal_force: 200.0      # [N] unilateral support minimum
      stability_min_margin: 0.10   # [m] below this margin the gait should change the support set
    operator:
      # The operator's radio (scripts/drive.py): joystick buttons that call the body controller's
      # services on a press. The enable (dead-man) button and the axes are the body node's joy.* parameters.
      stand_button: 0
      motion_button: 1
      utility_button: 2
      walk_button: 3
      altitude_up_button: 5
      altitude_down_button: 6
      altitude_step: 0.05          # [m]
    transport:
      # Lockstep transport (mecant_config.timing): what each hop of the graph adds between the instant
      # a message answers (its stamp) and the instant its receiver may use it, applied identically in one
      # process, with one process per node and offline. Jitter is uniform in [0, jitter), drawn from
      # transport.seed, the message's source and stamp.
      sensor_delay: 0.0            # [s] simulator -> leg and body (LegSensors, Imu)
      sensor_jitter: 0.0           # [s]
      valve_delay: 0.0             # [s] leg -> valves (ValveCommand)
      valve_jitter: 0.0            # [s]
      state_delay: 0.0             # [s] leg -> body (LegState)
      state_jitter: 0.0            # [s]
      command_delay: 0.0           # [s] body -> leg (LegCommand)
      command_jitter: 0.0          # [s]
      seed: 0                      # jitter seed; the runners set it to the run's seed
      timeout: 4.0                 # [s] wall time the body waits for a leg state (legs 1.5x, simulator 2x);
                                   # longer than DDS's 3 s heartbeat, which resends a lost reliable message
    sim:
      # PyBullet simulator (mecant_sim.simulation); sensor noise from a seeded generator
      physics_period: 0.001        # [s] physics and hydraulics step (>= 1 kHz)
      sensor_period: 0.01          # [s] sensors at 100 Hz (the leg computer sampled every 10 ms, 5.2)
      clock_period: 0.005          # [s] /clock publishing interval (timers follow it; in the lockstep /clock comes
                                   # with the sensor samples only)
      valve_timeout: 0.1           # [s] a valve whose command is older than this closes
      valve_delay: 0.01            # [s] radial and rotary valves are written 10 ms after the vertical (1.2.2)
      inclinometer_time_constant: 0.3   # [s] damping of the inclinometer (4.1.3). est.
      noise_position: 1.0e-4       # [m] potentiometer noise (1 sigma). est.
      noise_velocity: 2.0e-3       # [m/s] differentiated-potentiometer speed noise. est.
      noise_pressure: 2.0e+4       # [Pa] pressure sensor noise. est.
      noise_ripple: 5.0e+4         # [Pa] pump ripple amplitude on the supply line (5.2). est.
      noise_ripple_frequency: 150.0  # [Hz] pump ripple frequency. est.
      noise_gyro: 2.0e-3           # [rad/s] rate gyro noise. est.
      noise_inclinometer: 2.0e-3   # [rad] inclinometer noise. est.
      noise_accelerometer: 0.02    # [m/s^2] accelerometer noise (a MEMS IMU's at 100 Hz). est.
