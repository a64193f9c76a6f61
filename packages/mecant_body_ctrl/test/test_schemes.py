"""The schemes' foot places (decomposed, 6.2; position baseline) and each leg's command."""
import numpy as np
import pytest

from mecant_body_ctrl.controller import BodyOutput, LegInput
from mecant_body_ctrl.feasibility import Feasibility
from mecant_body_ctrl.schemes import FootPlaces, leg_commands
from mecant_config import params
from mecant_leg_ctrl.leg import MODE_DECOMPOSED, MODE_POSITION, MODE_SUPPORT, MODE_SWING

P = params.load()
CENTRES = np.asarray(P['machine.nominal_feet']).reshape(6, 3)
DT = P['body_control.period']
SIX = [1, 2, 3, 4, 5, 6]


def legs(shift=(0.0, 0.0, 0.0)):
    return {i: LegInput(CENTRES[i - 1] + shift, np.zeros(3), 0.0, force=np.array([0.0, 0.0, 8000.0]))
            for i in SIX}


def update(places, legs, leg_mode, body_motion=None):
    places.update(legs, SIX, DT, roll=0.0, pitch=0.0, leg_mode=leg_mode, force_held=set(), body_motion=body_motion)


def test_a_foot_keeps_the_place_where_it_joined_and_the_place_moves_against_the_body():
    places = FootPlaces(P)
    update(places, legs(), 'decomposed')
    update(places, legs((0.01, 0.0, -0.02)), 'decomposed')   # the feet drift
    t = places.targets('decomposed', 0.61, set())
    assert t[1][:2] == pytest.approx(CENTRES[0][:2])                  # held where it joined ...
    assert t[1][2] == pytest.approx(CENTRES[0][2] - 0.02)              # ... at the foot's present height
    update(places, legs(), 'decomposed', body_motion=(np.array([0.3, 0.0, 0.0]), 0.0))
    assert places.targets('decomposed', 0.61, set())[1][0] == pytest.approx(CENTRES[0][0] - 0.3 * DT)
    assert 1 not in places.targets('decomposed', 0.61, {1})           # being loaded: force control alone


def test_the_position_baseline_holds_every_foot_at_the_altitude_reference():
    places = FootPlaces(P)
    update(places, legs((0.0, 0.0, 0.05)), 'position')
    assert all(t[2] == pytest.approx(-0.7) for t in places.targets('position', 0.7, set()).values())


def test_each_leg_gets_the_command_of_its_scheme_and_role():
    out = BodyOutput({1: np.array([100.0, 50.0, 8000.0]), 2: np.array([0.0, 0.0, 8000.0])}, np.zeros(6), np.zeros(6),
                     Feasibility(), 1.0, [1, 2], 0.61, 0.0, 0.0, (0, 0, 0), 0.0,
                     positions={1: CENTRES[0]}, search=[3], swing={4: CENTRES[3] + [0.0, 0.0, 0.2]},
                     foot_velocity={1: np.array([0.0, 0.0, -0.1]), 2: np.array([0.0, 0.0, -0.1])})
    full = leg_commands(out, 'support', 500.0)
    assert full[1][0] == MODE_SUPPORT and full[1][1] == pytest.approx([100.0, 50.0, 8000.0])
    dec = leg_commands(out, 'decomposed', 500.0)
    assert dec[1][0] == MODE_DECOMPOSED and dec[1][2] == pytest.approx(CENTRES[0])
    assert dec[2][0] == MODE_SUPPORT and dec[2][1] == pytest.approx([0.0, 0.0, 8000.0])   # no place: vertical only
    position = leg_commands(out, 'position', 500.0)
    assert position[1][0] == MODE_POSITION
    assert full[3] == (MODE_SUPPORT, pytest.approx([0.0, 0.0, 500.0]), pytest.approx(np.zeros(3)),
                       pytest.approx(np.zeros(3)))   # searching down, asked no speed
    assert full[4][0] == MODE_SWING and 5 not in full
    # the foot velocity goes to force-controlled supporting legs only
    assert full[1][3] == pytest.approx([0.0, 0.0, -0.1]) and dec[1][3] == pytest.approx([0.0, 0.0, -0.1])
    assert dec[2][3] == pytest.approx([0.0, 0.0, -0.1])
    assert position[1][3] == pytest.approx(np.zeros(3)) and full[4][3] == pytest.approx(np.zeros(3))
