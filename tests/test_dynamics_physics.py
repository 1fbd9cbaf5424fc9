"""The vehicle dynamics against quasi-static rigid-body balances (wrdyn.dynamics.statics):
the vertical load in a canted curve, the load transfer (curving, displaced weights,
gyroscopics), the car body's lean with its -m g h, and the wheel loads on the contact
constraint against elastic contact. Short runs from dyn.quasi_static; the issue's long runs
are in benchmarks/check_dynamics_physics.py."""
import numpy as np
import pytest

import wrdyn
from wrdyn import dynamics as dyn
from wrdyn.dynamics import statics as st

V, R, CANT = 40.0, 1000.0, 0.1


def _means(r, t_from):
    sel = r.t >= t_from
    return {n: float(np.mean(r[n][sel])) for n in r.names}


@pytest.fixture(scope="module")
def curving_vehicle():
    m = dyn.preset("manchester-vehicle", contact="hertz-fastsim")
    track = dyn.Track(radius=R, cant=CANT)
    r = dyn.simulate(m, speed=V, t_end=1.0, track=track, initial=dyn.quasi_static(m, V, track),
                     method="rk4", dt=2e-3)
    return m, r, _means(r, 0.5)


def test_steady_curve_wheels_carry_weight_and_curving(curving_vehicle):
    m, r, means = curving_vehicle
    a_y, a_n = st.accelerations(V, R, CANT)
    mass = sum(b[0] for b in m.assembly.bodies)
    fz = sum(means[f"ws{k}.{s}.Fz"] for k in range(1, 5) for s in ("left", "right"))
    # M (g cos c + V^2/R sin c) = 440.1 kN, 0.86 % above M g; measured -7e-5
    assert fz / (mass * a_n) - 1 == pytest.approx(0.0, abs=1e-3)
    assert means["body.z"] < -1e-3          # the body sinks into its springs (it rose before)


def test_steady_curve_load_transfer_is_the_rigid_body_balance(curving_vehicle):
    m, r, means = curving_vehicle
    moment = st.wheel_load_moment(m, means, R)
    balance = st.roll_balance(m, means, V, R, CANT)
    # measured +0.75 % (the limit 3 %); without the displaced weights -35 %
    assert moment / balance - 1 == pytest.approx(0.0, abs=0.02)
    assert np.std(r["body.roll"][r.t >= 0.5]) < 5e-4      # steady: no sway left


def test_car_body_lean_has_its_minus_m_g_h(curving_vehicle):
    m, r, means = curving_vehicle
    lean, phi_f = st.body_lean(m, means, V, R, CANT)
    # measured +1.4 %; without the preload's -m g h the lean is 28 % smaller
    assert (means["body.roll"] - phi_f) / lean - 1 == pytest.approx(0.0, abs=0.03)
    assert lean < -0.02                    # leans outward, 1.7 degrees


def test_gyroscopic_load_transfer_uses_the_yaw_rate_against_the_ground():
    """A suspended wheelset with a large spin inertia on a curve with balanced cant: its
    load transfer is the gyroscopic I_yy (V / r0)(V / R), 3.5 kN m here (the rest: its
    own weight shifted by its curving offset)."""
    ws = wrdyn.Wheelset("S1002", "UIC60", nominal_radius=0.46)
    m = dyn.WheelsetModel(wheelset=ws, contact="hertz-fastsim", spin_inertia=1000.0,
                          **dyn.models.SUSPENDED_WHEELSET)
    cant = 1.5 * np.sin(np.arctan(V ** 2 / R / 9.81))
    track = dyn.Track(radius=R, cant=cant)
    r = dyn.simulate(m, speed=V, t_end=0.3, track=track, initial=dyn.quasi_static(m, V, track),
                     method="rk4", dt=2e-3)
    means = _means(r, 0.15)
    r0 = m.assembly.wheelsets[0][6]
    gyro = 1000.0 * (V / r0) * (V / R)
    # the lateral spring to the track-following frame pulls at the axle's height
    spring = r0 * -dyn.models.SUSPENDED_WHEELSET["ky"] * means["y"]
    moment = st.wheel_load_moment(m, means, R)
    assert moment == pytest.approx(st.roll_balance(m, means, V, R, cant) + spring, rel=0.02)
    assert moment - spring == pytest.approx(gyro, rel=0.1)


def test_constraint_load_transfer_follows_elastic_contact_with_lateral_inertia():
    """The Manchester bogie at 75 m/s started at 5 mm (its first 0.12 s: the wheelset's
    lateral acceleration reaches 7 m/s^2): the load transfer Q_R - Q_L on the contact
    constraint (roll balance with the wheelset's lateral inertia) against elastic contact
    started in the same state, both averaged over 20 ms (the elastic run's undamped 200 Hz
    wheel-on-rail vibration). Measured RMS differences 4.1 and 2.6 % of the static wheel load;
    the split without the lateral inertia (the constraint's Q_R - Q_L plus r0 m y'' / b) is
    off by 9.9 and 4.9 %."""
    mc = dyn.preset("manchester-bogie", contact="hertz-fastsim")
    rc = dyn.simulate(mc, speed=75.0, t_end=0.12, initial={"ws1.y": 5e-3}, method="rk4",
                      dt=1e-3)
    me = dyn.preset("manchester-bogie", contact="hertz-fastsim", normal="elastic")
    q = dyn.quasi_static(me, 75.0, dyn.Track())          # the static penetrations
    for w in ("ws1.", "ws2."):
        q[w + "z"] += rc[w + "z"][0]
        q[w + "roll"] = rc[w + "roll"][0]
    q["ws1.y"] = 5e-3
    re = dyn.simulate(me, speed=75.0, t_end=0.12, initial=q, rtol=1e-4, dt_out=1e-4)
    q0 = mc.static_wheel_load_total / 4
    box = np.ones(20) / 20
    smooth = lambda v: np.convolve(v, box, mode="valid")[10:]
    rms = lambda v: float(np.sqrt(np.mean(v ** 2)))
    r0, b, mass = mc.assembly.wheelsets[0][6], mc.assembly.wheelsets[0][5], mc.assembly.bodies[1][0]
    for w in ("ws1.", "ws2."):
        dq = rc[w + "right.Q"] - rc[w + "left.Q"]
        quasi_static = dq + r0 * mass * np.gradient(rc[w + "vy"], rc.t) / b
        dq_e = np.interp(rc.t, re.t, re[w + "right.Fz"] - re[w + "left.Fz"])
        err = rms(smooth(dq) - smooth(dq_e)) / q0
        assert err < 0.06
        assert rms(smooth(quasi_static) - smooth(dq_e)) / q0 > 1.5 * err
