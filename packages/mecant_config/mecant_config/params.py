"""Machine parameters: the schema, the YAML loader and validation.

The values live in ``config/mecant1.yaml`` (a ROS 2 parameters file); this
module says what each one means, its type, its allowed range and whether it
may change at run time. Nodes declare their parameters from :data:`SCHEMA`
(see :mod:`mecant_config.ros_params`); tests and scripts call :func:`load`.
No rclpy here.
"""
from __future__ import annotations

import math
import os
import pathlib
from dataclasses import dataclass
from typing import Any, Mapping

import yaml

__all__ = ['Spec', 'SCHEMA', 'ParameterError', 'default_path', 'load', 'validate', 'flatten', 'check_value', 'parse_overrides',
           'test_leg']


class ParameterError(ValueError):
    """A parameter file or value is wrong; the message names the key."""


@dataclass(frozen=True)
class Spec:
    """What one parameter is: kind, range, length, description, mutability."""

    kind: type                 # float, int, bool, str, or list (of float)
    description: str
    lo: float | None = None    # inclusive range for numbers (each element for lists)
    hi: float | None = None
    length: int | None = None  # fixed list length
    choices: tuple[str, ...] = ()
    read_only: bool = True


def _f(desc, lo, hi, read_only=True):
    return Spec(float, desc, lo, hi, read_only=read_only)


def _l(desc, n, lo, hi, read_only=True):
    return Spec(list, desc, lo, hi, length=n, read_only=read_only)


SCHEMA: dict[str, Spec] = {
    'machine.mass': _f('body mass M_v [kg] (List 1)', 100.0, 5000.0),
    'machine.gravity': _f('gravitational acceleration [m/s^2]', 9.0, 10.0),
    'machine.inertia': _l('principal inertia Ixx Iyy Izz [kg m^2] (Eq. 7, 20)', 3, 1.0, 1e5),
    'machine.cg_offset': _l('centre of gravity in the body frame [m] (Eq. 14)', 3, -0.5, 0.5),
    'machine.belly_altitude': _f('altitude of the body lying on the floor [m] (6.2)', 0.1, 1.0),
    'machine.nominal_altitude': _f('nominal standing altitude [m] (List 1)', 0.2, 1.5),
    'machine.hip_positions': _l('leg frame origins of legs 1..6 in the body frame, xyz each [m]', 18, -3.0, 3.0),
    'machine.nominal_feet': _l('middle of the CWV of legs 1..6, body frame, xyz each [m] (List 1)', 18, -3.0, 3.0),
    'machine.body_size': _l('body box length, width, height [m] (simulator)', 3, 0.1, 10.0),
    'leg.k_r': _f('horizontal magnification K_r [-] (App. A)', 1.0, 20.0),
    'leg.k_v': _f('vertical magnification K_v [-], negative (App. A)', -20.0, -1.0),
    'leg.r0': _f('radial offset R_0 [m] (App. A)', 0.0, 1.0),
    'leg.h0': _f('vertical offset H_0 [m] (App. A)', -2.0, 0.5),
    'leg.s_r_range': _l('radial piston stroke [m]', 2, 0.0, 1.0),
    'leg.s_v_range': _l('vertical piston stroke [m]', 2, 0.0, 1.0),
    'leg.alpha_half_range': _f('rotation either side of the outward direction [rad]', 0.05, 1.5),
    'leg.end_of_stroke_margin': _f('distance to an end stop reported as near [m]', 0.0, 0.1),
    'leg.foot_radius': _f('foot sphere radius [m]', 0.01, 0.5),
    'leg.mass': _f('moving leg mass [kg]', 1.0, 500.0),
    'hydraulics.supply_pressure': _f('supply pressure / pump compensator setting [Pa] (1.2)', 1e6, 4e7),
    'hydraulics.max_pressure': _f('chamber relief pressure [Pa]', 1e6, 6e7),
    'hydraulics.area_a': _l('a-chamber areas, horizontal and vertical [m^2] (Table 1)', 2, 1e-5, 1e-2),
    'hydraulics.area_b': _l('b-chamber areas, horizontal and vertical [m^2] (Table 1)', 2, 1e-5, 1e-2),
    'hydraulics.rot_displacement': _f('rotary motor displacement [m^3/rad] (Table 1)', 1e-7, 1e-3),
    'hydraulics.bulk_modulus': _f('oil bulk modulus B_oil [Pa] (Eq. 63)', 1e8, 3e9),
    'hydraulics.hose_volume': _f('hose and pipe oil volume per chamber [m^3] (Eq. 65)', 1e-6, 1e-2),
    'hydraulics.hose_compliance': _l('hose compliance dV_hose per chamber [m^3/Pa] (Eq. 65-68), per axis', 3, 0.0, 1e-9),
    'hydraulics.valve_gain': _l('valve flow factor k_f per actuator [m^3/s/(V sqrt(Pa))] (Eq. 65-68)', 3, 1e-12, 1e-5),
    'hydraulics.valve_deadzone': _f('valve dead zone [V] (5.1.1)', 0.0, 0.5),
    'hydraulics.valve_underlap': _f('valve null underlap [V]: blocked-port pressure gain (Fig. 35)', 0.001, 2.5),
    'hydraulics.leakage': _f('leakage coefficient c_v [m^3/s/Pa] (Eq. 69)', 0.0, 1e-9),
    'hydraulics.vapour_pressure': _f('cavitation floor, gauge [Pa] (Fig. 42)', -1.01e5, 0.0),
    'hydraulics.coulomb_friction': _l('sliding friction per actuator [N, N, N m] (Eq. 62)', 3, 0.0, 1e4),
    'hydraulics.stiction_friction': _l('breakaway friction per actuator [N, N, N m] (Fig. 44)', 3, 0.0, 1e4),
    'hydraulics.viscous_friction': _l('viscous friction per actuator [N s/m, N s/m, N m s] (Eq. 62)', 3, 0.0, 1e6),
    'hydraulics.stiction_velocity': _f('speed below which a piston sticks [m/s]', 1e-5, 0.1),
    'hydraulics.piston_mass': _l('moving mass reduced to each piston [kg, kg, kg m^2]', 3, 0.01, 1e3),
    'hydraulics.leg_stiffness': _l('leg compliance k_leg per actuator [N/m, N/m, N m/rad] (Fig. 38)', 3, 1e2, 1e9),
    'hydraulics.leg_damping': _l('damping parallel to k_leg [N s/m, N s/m, N m s]', 3, 0.0, 1e6),
    'hydraulics.pump_flow': _f('maximum pump flow [m^3/s] (Figs. 9-10)', 1e-5, 1e-2),
    'hydraulics.pump_band': _f('pump pressure-compensator band [Pa]', 1e4, 1e7),
    'hydraulics.accumulator_volume': _f('accumulator gas volume [m^3]', 1e-5, 0.1),
    'hydraulics.da_bits': Spec(int, 'DA converter resolution [bits] (1.2.2)', 4, 24),
    'hydraulics.voltage_limit': _f('valve voltage limit [V] (1.2.2)', 0.1, 10.0),
    'test_leg.supply_pressure': _f('test leg: supply pressure [Pa] (1.2: 120 bar)', 1e6, 4e7),
    'test_leg.area_a': _l('test leg: a-chamber areas, horizontal and vertical [m^2] (Table 1, 120 bar)', 2, 1e-5, 1e-2),
    'test_leg.area_b': _l('test leg: b-chamber areas, horizontal and vertical [m^2] (Table 1, 120 bar)', 2, 1e-5, 1e-2),
    'test_leg.rot_displacement': _f('test leg: rotary motor displacement [m^3/rad] (Table 1, 120 bar)', 1e-7, 1e-3),
    'test_leg.hose_compliance': _l('test leg: hose compliance per chamber [m^3/Pa], per axis (Fig. 44)', 3, 0.0, 1e-9),
    'test_leg.pi_p_gain': _f('test leg: PI proportional gain [V/N] (5.3.2)', 0.0, 1e-2),
    'test_leg.pi_table_gain': _l('test leg: I-gain table over leg_control.pi_table_force [V/(N s)] (Fig. 52)', None,
                                 0.0, 1e-1),
    'leg_control.servo_period': _f('leg servo interval [s] (1.2.2)', 0.001, 0.2),
    'leg_control.controller': Spec(str, 'force controller (5.3)', choices=('pi', 'compliance', 'fuzzy', 'hybrid'),
                                   read_only=False),
    'leg_control.axis_scale': _l('force-domain scale horizontal, vertical, rotary (5.4.1)', 3, 1e-4, 10.0),
    'leg_control.pi_p_gain': _f('PI proportional gain [V/N] (5.3.2)', 0.0, 1e-2, read_only=False),
    'leg_control.pi_table_force': _l('I-gain table: |force reference| breakpoints [N] (Fig. 52)', None, 0.0, 1e5),
    'leg_control.pi_table_gain': _l('I-gain table: gains [V/(N s)] (Fig. 52)', None, 0.0, 1e-1),
    'leg_control.pi_reschedule': _f('relative reference change that re-schedules the I-gain (5.3.2)', 0.0, 1.0),
    'leg_control.pi_integral_limit': _f('clamp of the integral term [V] (5.3.2)', 0.0, 5.0),
    'leg_control.predictor_rate': _l('dead-time predictor: Eq. 70 force rate per volt, horizontal, vertical, '
                                   'rotary [N/(V s), N m/(V s)]; 0 = off', 3, 0.0, 1e7),
    'leg_control.compliance_p': _f('compliance controller P [m/N] (5.3.1)', 0.0, 1e-3),
    'leg_control.compliance_i': _f('compliance controller I [m/N per cycle] (5.3.1)', 0.0, 1e-3),
    'leg_control.compliance_filter': _f('weight of the previous correction (5.3.1)', 0.0, 1.0),
    'leg_control.fuzzy_force_classes': _l('fuzzy parameter set limits small/medium [N] (5.3.3)', 2, 0.0, 1e5),
    'leg_control.fuzzy_error_gain': _l('fuzzy error gain per set [1/N] (5.3.3)', 3, 0.0, 1.0),
    'leg_control.fuzzy_rate_gain': _l('fuzzy rate gain per set [s/N] (5.3.3)', 3, 0.0, 1.0),
    'leg_control.fuzzy_output_gain': _l('fuzzy output gain per set [V] (5.3.3)', 3, 0.0, 5.0),
    'leg_control.fuzzy_c': _f('C of Fig. 55 [-] (5.3.3)', 0.01, 1.0),
    'leg_control.fuzzy_w': _f('W of Fig. 55 [-] (Eq. 74)', 0.01, 2.0),
    'leg_control.hybrid_force_gain': _f('K_f of Eq. 76 [V/N]', 0.0, 1e-1),
    'leg_control.hybrid_position_gain': _f('K_p of Eq. 76 [V/m]', 0.0, 1e4),
    'leg_control.friction_feedforward': Spec(bool, 'friction feedforward on (5.4)', read_only=False),
    'leg_control.ff_duration': _f('duration of static friction compensation [s] (5.4.1)', 0.0, 2.0),
    'leg_control.ff_force_classes': _l('Table 3 classes of the new |reference| [N]', 4, 0.0, 1e5),
    'leg_control.ff_change_limit': _f('Table 3 limit between small and large changes [N]', 0.0, 1e5),
    'leg_control.ff_small_change': _l('Table 3 small-change compensation (decrease, increase) per class [N]',
                                      8, -1e4, 1e4),
    'leg_control.ff_large_change': _l('Table 3 large-change compensation (decrease, increase) per class [N]',
                                      8, -1e4, 1e4),
    'leg_control.ff_coulomb': _l('Fig. 73 Coulomb compensation per actuator [N, N, N m]', 3, 0.0, 1e4),
    'leg_control.ff_viscous': _l('Fig. 73 viscous compensation per actuator [N s/m, ..]', 3, 0.0, 1e6),
    'leg_control.ff_speed_threshold': _f('speed below which an actuator is at rest [m/s]', 0.0, 0.1),
    'leg_control.speed_filter': _f('weight of the new sample in the speed filter (5.4.2)', 0.01, 1.0),
    'leg_control.contact_force': _f('vertical actuator force meaning ground contact [N]', 0.0, 2e4),
    'leg_control.position_gain': _l('position loop gain, decomposed support and hold [V/m, V/m, V/rad]', 3, 0.0,
                                    1e4),
    'leg_control.position_damping': _l('piston-speed damping of the decomposed position loops [V/(m/s), V/(m/s), V/(rad/s)]', 3,
                                       0.0, 1e4),
    'leg_control.swing_damping': _l('piston-speed damping in position mode [V/(m/s), V/(m/s), V/(rad/s)]', 3,
                                    0.0, 1e4),
    'leg_control.position_feedforward': _l('reference-speed feedforward of the position loops [V/(m/s), V/(m/s), V/(rad/s)]',
                                           3, 0.0, 1e3),
    'leg_control.support_feedforward': _l('force-controlled actuators: voltage per actuator speed the commanded foot '
                                          'velocity asks [V/(m/s), V/(m/s), V/(rad/s)]', 3, 0.0, 1e3),
    'leg_control.swing_pressure_feedback': _l('transient actuator-force feedback in position mode [V/N, V/N, V/(N m)]',
                                              3, 0.0, 1.0),
    'leg_control.hold_pressure_feedback': _l('transient actuator-force feedback of a leg holding its joints (IDLE, '
                                             'lost commander) [V/N, V/N, V/(N m)]', 3, 0.0, 1.0),
    'leg_control.swing_pressure_time': _f('time constant of the low-pass that the pressure feedback subtracts [s]',
                                          0.05, 100.0),
    'leg_control.friction_guard_ratio': _f('decomposed mode: horizontal/commanded normal foot force that the horizontal '
                                           'position loops hold at most (a swing touching down: /measured normal) [-]',
                                           0.0, 2.0),
    'leg_control.friction_guard_gain': _l('decomposed mode and touching-down swings: voltage per actuator-force error '
                                          'against that guarded foot force [V/N, V/N, V/(N m)]', 3, 0.0, 1.0),
    'leg_control.swing_gain': _l('position loop gain, position mode: swing, placement, baseline [V/m, V/m, V/rad]', 3,
                                 0.0, 1e4),
    'leg_control.position_speed': _l('rate limit of position references [m/s, m/s, rad/s]', 3, 0.0, 10.0),
    'leg_control.position_braking': _l('deceleration of a lagging position reference closing on its goal '
                                       '[m/s^2, m/s^2, rad/s^2]', 3, 0.01, 1e6),
    'body_control.period': _f('body force loop interval [s] (4.4)', 0.005, 0.5),
    'body_control.rule_period': _f('altitude/attitude rule interval [s] (4.1.3)', 0.01, 1.0),
    'body_control.stale_leg_timeout': _f('age after which a leg state is stale [s]', 0.01, 1.0),
    'body_control.accel_filter': _f('exponential filter weight of new accelerations (Eq. 17)', 0.0, 1.0),
    'body_control.odometry_filter': _f('exponential filter weight of a new odometry speed [-]', 0.01, 1.0),
    'body_control.accelerometer_fusion': Spec(bool, 'the odometry speed filter integrates the IMU\'s acceleration'),
    'body_control.k_fric': _f('general friction compensation k_fric [N s/m] (Eq. 21)', 0.0, 1e5),
    'body_control.max_speed': _l('joystick full-scale velocity vx vy vz [m/s]', 3, 0.0, 2.0),
    'body_control.max_rate': _l('joystick full-scale rates wx wy wz [rad/s]', 3, 0.0, 2.0),
    'body_control.joy_timeout': _f('no /joy for this long counts as the dead-man released [s]', 0.05, 2.0),
    'body_control.stop_time': _f('a released dead-man ramps the velocity references from full scale to zero in this '
                                 'time [s]', 0.05, 2.0),
    'body_control.workspace_horizon': _f('motion mode: a supporting foot this close (in time) to the edge of its CWV '
                                         'slows the body [s]', 0.1, 10.0),
    'body_control.utility_fc': _f('constant utility force component F_c [N] (Eq. 9-11)', 0.0, 2e4),
    'body_control.utility_fmax': _f('maximum utility force F_pmax [N] (Eq. 9-11)', 0.0, 5e4),
    'body_control.utility_point': _l('utility force attachment point r_u [m] (Eq. 25)', 3, -5.0, 5.0),
    'body_control.utility_ramp': _f('ramp-down time of the utility force on dead-man release [s]', 0.0, 2.0),
    'body_control.altitude_range': _l('allowed altitude references [m]', 2, 0.0, 2.0),
    'body_control.rules_altitude_6': _l('rule controller parameters, altitude, 6 legs (4.1.3)', 14, -1e6, 1e6),
    'body_control.rules_altitude_5': _l('rule controller parameters, altitude, 5 legs (4.1.3)', 14, -1e6, 1e6),
    'body_control.rules_altitude_4': _l('rule controller parameters, altitude, 4 legs (4.1.3)', 14, -1e6, 1e6),
    'body_control.rules_attitude_6': _l('rule controller parameters, attitude, 6 legs (4.1.3)', 14, -1e6, 1e6),
    'body_control.rules_attitude_5': _l('rule controller parameters, attitude, 5 legs (4.1.3)', 14, -1e6, 1e6),
    'body_control.rules_attitude_4': _l('rule controller parameters, attitude, 4 legs (4.1.3)', 14, -1e6, 1e6),
    'body_control.ground_search_force': _f('foot force ordered to legs without contact [N] (5.3.5)', 0.0, 5e3),
    'body_control.altitude_damping': _f('altitude rate damping added to the rule force [N s/m]', 0.0, 1e6,
                                        read_only=False),
    'body_control.attitude_damping': _l('roll, pitch rate damping added to the rule torques [N m s/rad]', 2, 0.0,
                                        1e6, read_only=False),
    'body_control.altitude_stiffness': _f('altitude error stiffness added to the rule force [N/m]', 0.0, 1e6,
                                          read_only=False),
    'body_control.attitude_stiffness': _l('roll, pitch error stiffness added to the rule torques [N m/rad]', 2, 0.0,
                                          1e7, read_only=False),
    'body_control.attitude_damping_4': _l('roll, pitch rate damping on four supporting legs [N m s/rad]', 2, 0.0,
                                          1e6, read_only=False),
    'body_control.attitude_stiffness_4': _l('roll, pitch error stiffness on four supporting legs [N m/rad]', 2,
                                            0.0, 1e7, read_only=False),
    'body_control.sinkage_limit': _f('most sinkage of one supporting foot the altitude counts [m] (soft soil); '
                                     '0 = altitude over the feet as they are (4.1.3)', 0.0, 0.5),
    'body_control.sinkage_deadband': _f('sinkage estimate not counted: what it reads on rigid ground [m]', 0.0, 0.2),
    'body_control.support_ramp_time': _f('unloading ramp of a leg leaving the support [s] (4.4)', 0.0, 5.0),
    'body_control.support_thrust_exponent': _f('a ramping leg carries w**this of its distributed horizontal force '
                                               '(w: its share of the vertical); 1 = in proportion', 1.0, 4.0),
    'body_control.lift_height': _f('height a lifted leg is raised above where it left the ground [m]', 0.0, 0.5),
    'body_control.attitude_fusion_time': _f('gyro/inclinometer fusion time constant [s]; 0 = inclinometer only',
                                            0.0, 60.0),
    'body_control.leg_mode': Spec(str, 'support-leg scheme: support (all force, 4.3), decomposed (6.2) '
                                  'or position (every actuator position-controlled: the baseline)',
                                  choices=('support', 'decomposed', 'position'), read_only=False),
    'body_control.thrust_filter': _f('weight of a new sample in the thrust filter (6.2) [-]', 0.0, 1.0),
    'body_control.decomposed_admittance': _f('decomposed (6.2): horizontal places yield to the internal thrusts [m/(N s)]',
                                             0.0, 1e-2),
    'body_control.velocity_gain': _f('body velocity feedback in motion/walk modes [N/(m/s)]', 0.0, 1e6),
    'body_control.velocity_integral_gain': _f('integral of the body velocity error in walk mode [N/m]',
                                              0.0, 1e6),
    'body_control.velocity_integral_limit': _f('clamp of the velocity integral\'s force [N]', 0.0, 1e5),
    'body_control.velocity_predictor': Spec(bool, 'the velocity loop\'s Smith predictor behind transport delay '
                                            '(the body\'s mass, the four hops\' round trip)'),
    'body_control.yaw_rate_gain': _f('yaw rate feedback in motion/walk modes [N m/(rad/s)]', 0.0, 1e6),
    'gait.kind': Spec(str, 'gait: free (Halme et al. 1993, 6.1), tripod, tetrapod or wave',
                      choices=('free', 'tripod', 'tetrapod', 'wave'),
                      read_only=False),
    'gait.cwv_radius': _f('horizontal radius of each foot\'s constrained working volume [m]', 0.02, 0.35),
    'gait.transfer_turn_rate': _f('mean rotary speed of a transfer the leg can follow; longer ones take longer [rad/s]',
                                  0.05, 10.0),
    'gait.swing_time': _f('lift + transfer + place time of a step [s]', 0.2, 5.0),
    'gait.step_height': _f('foot clearance over lift-off and landing heights [m]', 0.0, 0.4),
    'gait.search_speed': _f('downward speed of a foot searching for the ground [m/s]', 0.01, 1.0),
    'gait.search_depth': _f('how far below the expected ground a foot searches [m]', 0.0, 0.5),
    'gait.duty_horizon': _f('free gait: a support leg with less duty time than this steps [s]', 0.0, 30.0),
    'gait.placement': _f('landing point ahead of the CWV centre, fraction of its radius [-]', 0.0, 1.0),
    'gait.load_reserve': _f('the legs that stay must carry this much more than the weight [-]', 0.0, 1.0),
    'gait.step_patience': _f('a step whose leg the others cannot yet relieve waits this long before it is '
                             'called off [s]', 0.0, 5.0),
    'body_control.stabilising_gain': _f('stabilising force gain [N/m] (4.3)', 0.0, 1e6),
    'body_control.stabilising_max': _f('stabilising force cap [N]', 0.0, 1e5),
    'distribution.method': Spec(str, 'leg force distribution (4.3)', choices=('pseudoinverse', 'two_phase', 'qp'),
                                read_only=False),
    'distribution.plane': Spec(str, 'two-phase optimisation plane (4.3.1)', choices=('body', 'terrain', 'force_normal'),
                               read_only=False),
    'distribution.mu': _f('friction coefficient of the friction pyramid [-]', 0.05, 2.0, read_only=False),
    'distribution.min_normal_force': _f('minimum support force [N]', 0.0, 1e4, read_only=False),
    'distribution.stability_min_margin': _f('stability margin below which the support set should change [m]',
                                            0.0, 1.0),
    'operator.stand_button': Spec(int, 'joystick button: body mode stand (scripts/drive.py)', 0, 31),
    'operator.motion_button': Spec(int, 'joystick button: body mode motion', 0, 31),
    'operator.utility_button': Spec(int, 'joystick button: body mode utility', 0, 31),
    'operator.walk_button': Spec(int, 'joystick button: body mode walk', 0, 31),
    'operator.altitude_up_button': Spec(int, 'joystick button: altitude reference up one step', 0, 31),
    'operator.altitude_down_button': Spec(int, 'joystick button: altitude reference down one step', 0, 31),
    'operator.altitude_step': _f('altitude reference step of the up/down buttons [m]', 0.005, 0.2),
    'transport.sensor_delay': _f('lockstep: delay of a sensor sample (LegSensors, Imu) to its controller [s]', 0.0, 0.1),
    'transport.sensor_jitter': _f('lockstep: seeded jitter added to transport.sensor_delay, uniform in [0, this) [s]',
                                  0.0, 0.01),
    'transport.valve_delay': _f('lockstep: delay of a leg\'s valve command to its valves [s]', 0.0, 0.1),
    'transport.valve_jitter': _f('lockstep: seeded jitter added to transport.valve_delay [s]', 0.0, 0.04),
    'transport.state_delay': _f('lockstep: delay of a LegState to the body controller [s]', 0.0, 0.1),
    'transport.state_jitter': _f('lockstep: seeded jitter added to transport.state_delay [s]', 0.0, 0.04),
    'transport.command_delay': _f('lockstep: delay of a LegCommand to its leg [s]', 0.0, 0.1),
    'transport.command_jitter': _f('lockstep: seeded jitter added to transport.command_delay [s]', 0.0, 0.033),
    'transport.seed': Spec(int, 'lockstep: seed of the transport jitter (the run\'s seed)', 0, 2 ** 31 - 1),
    'transport.timeout': _f('lockstep: wall time the body controller waits for a leg state before it goes on '
                            'without it and reports the fault; a leg waits 1.5x this for the body\'s command, '
                            'the simulator 2x for a valve command or the operator [s]', 0.1, 60.0),
    'sim.physics_period': _f('physics and hydraulics step [s]', 1e-4, 2e-3),
    'sim.sensor_period': _f('sensor publishing interval [s]', 1e-3, 0.1),
    'sim.clock_period': _f('/clock publishing interval [s]', 1e-4, 0.1),
    'sim.valve_timeout': _f('valve command age that closes the valve [s]', 0.01, 1.0),
    'sim.valve_delay': _f('delay of the radial and rotary valve writes [s] (1.2.2)', 0.0, 0.04),
    'sim.inclinometer_time_constant': _f('inclinometer damping time constant [s] (4.1.3)', 0.0, 5.0),
    'sim.noise_position': _f('potentiometer noise [m]', 0.0, 0.01),
    'sim.noise_velocity': _f('actuator speed noise [m/s]', 0.0, 0.1),
    'sim.noise_pressure': _f('pressure sensor noise [Pa]', 0.0, 1e6),
    'sim.noise_ripple': _f('pump ripple amplitude [Pa] (5.2)', 0.0, 1e6),
    'sim.noise_ripple_frequency': _f('pump ripple frequency [Hz]', 1.0, 1000.0),
    'sim.noise_gyro': _f('rate gyro noise [rad/s]', 0.0, 0.1),
    'sim.noise_inclinometer': _f('inclinometer noise [rad]', 0.0, 0.1),
    'sim.noise_accelerometer': _f('accelerometer noise [m/s^2]', 0.0, 10.0),
}


def default_path() -> pathlib.Path:
    """The parameter file: $MECANT_PARAMS, else the installed share, else the source tree."""
    env = os.environ.get('MECANT_PARAMS')
    if env:
        return pathlib.Path(env)
    here = pathlib.Path(__file__).resolve().parent.parent / 'config' / 'mecant1.yaml'
    if here.exists():
        return here
    try:  # an installed (non-editable) package keeps it in share/
        from ament_index_python.packages import get_package_share_directory
        return pathlib.Path(get_package_share_directory('mecant_config')) / 'config' / 'mecant1.yaml'
    except Exception:  # pragma: no cover - nothing else to try
        return here


def flatten(tree: Mapping[str, Any], prefix: str = '') -> dict[str, Any]:
    """Nested YAML mapping -> ROS 2 dotted parameter names."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            out.update(flatten(value, name + '.'))
        else:
            out[name] = value
    return out


def check_value(name: str, spec: Spec, value: Any) -> Any:
    if spec.kind is bool:
        if not isinstance(value, bool):
            raise ParameterError(f'{name}: expected true/false, got {value!r}')
        return value
    if spec.kind is str:
        if not isinstance(value, str) or (spec.choices and value not in spec.choices):
            raise ParameterError(f'{name}: {value!r} is not one of {", ".join(spec.choices)}')
        return value
    values = value if spec.kind is list else [value]
    if spec.kind is list and not isinstance(value, list):
        raise ParameterError(f'{name}: expected a list, got {value!r}')
    if spec.length is not None and len(values) != spec.length:
        raise ParameterError(f'{name}: expected {spec.length} values, got {len(values)}')
    checked = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ParameterError(f'{name}: {v!r} is not a number')
        if spec.kind is int and not isinstance(v, int):
            raise ParameterError(f'{name}: {v!r} is not an integer')
        if not math.isfinite(v):
            raise ParameterError(f'{name}: {v!r} is not finite')
        if (spec.lo is not None and v < spec.lo) or (spec.hi is not None and v > spec.hi):
            raise ParameterError(f'{name}: {v!r} is outside [{spec.lo:g}, {spec.hi:g}]')
        checked.append(int(v) if spec.kind is int else float(v))
    return checked if spec.kind is list else checked[0]


def validate(flat: Mapping[str, Any]) -> dict[str, Any]:
    """Check every value against :data:`SCHEMA`; one clear error per bad key."""
    unknown = sorted(set(flat) - set(SCHEMA))
    if unknown:
        raise ParameterError(f'{unknown[0]}: unknown parameter (typo?)')
    missing = sorted(set(SCHEMA) - set(flat))
    if missing:
        raise ParameterError(f'{missing[0]}: missing from the parameter file')
    out = {name: check_value(name, SCHEMA[name], flat[name]) for name in SCHEMA}
    if len(out['leg_control.pi_table_force']) != len(out['leg_control.pi_table_gain']):
        raise ParameterError('leg_control.pi_table_gain: must have as many entries as pi_table_force')
    if len(out['leg_control.pi_table_force']) != len(out['test_leg.pi_table_gain']):
        raise ParameterError('test_leg.pi_table_gain: must have as many entries as leg_control.pi_table_force')
    if any(b <= a for a, b in zip(out['leg_control.pi_table_force'], out['leg_control.pi_table_force'][1:])):
        raise ParameterError('leg_control.pi_table_force: breakpoints must increase')
    for key in ('leg.s_r_range', 'leg.s_v_range', 'body_control.altitude_range'):
        if out[key][0] >= out[key][1]:
            raise ParameterError(f'{key}: lower bound must be below the upper bound')
    return out


def _number(v):
    """YAML 1.1 reads ``2e-3`` (no dot) as a string; a number is meant."""
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return v
    return v


def parse_overrides(items: list[str]) -> dict[str, object]:
    """``NAME=VALUE`` strings (VALUE in YAML, as ``--set`` takes them) -> {NAME: value}, each checked
    against :data:`SCHEMA`; a :class:`ParameterError` names the bad item."""
    out = {}
    for item in items:
        name, sep, text = item.partition('=')
        if not sep:
            raise ParameterError(f'--set {item!r}: expected NAME=VALUE')
        if name not in SCHEMA:
            raise ParameterError(f'--set {item!r}: unknown parameter {name!r}')
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise ParameterError(f'--set {item!r}: VALUE is not YAML: {exc}') from exc
        value = [_number(v) for v in value] if isinstance(value, list) else _number(value)
        try:
            out[name] = check_value(name, SCHEMA[name], value)
        except ParameterError as exc:
            raise ParameterError(f'--set {item!r}: {exc}') from exc
    return out


def load(path: str | os.PathLike | None = None, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Read a ROS 2 parameters file (``/**: ros__parameters:``) into a validated flat dict."""
    path = pathlib.Path(path) if path else default_path()
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ParameterError(f'{path}: cannot read the parameter file: {exc}') from exc
    try:
        tree = next(iter(doc.values()))['ros__parameters']
    except (AttributeError, StopIteration, KeyError, TypeError) as exc:
        raise ParameterError(f'{path}: expected "/**: ros__parameters:" at the top') from exc
    flat = flatten(tree)
    flat.update(overrides or {})
    return validate(flat)


def test_leg(p: Mapping[str, Any]) -> dict[str, Any]:
    """The parameters with the test leg's actuators in place of MECANT I's (1.2.1, Table 1).

    The thesis developed its force control on a test leg (120 bar, smaller actuators, its own
    PI tuning) and ran Figs. 43-61 and 66-72 on it; each ``test_leg.X`` replaces
    ``hydraulics.X`` or ``leg_control.X``. Applying it twice gives the same parameters.
    """
    out = dict(p)
    for name, value in p.items():
        if name.startswith('test_leg.'):
            key = name.split('.', 1)[1]
            out[f'hydraulics.{key}' if f'hydraulics.{key}' in SCHEMA else f'leg_control.{key}'] = value
    return out
