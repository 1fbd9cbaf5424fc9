"""Wheelset contact geometry: symmetry, closed forms on a cone, the seed's trends, gaps."""
import numpy as np
import pytest

import wrdyn
from wrdyn.geometry.wheelset import place_rail
from wrdyn.profiles import from_points, load_rail

FIELDS = ["y_wheel", "y_rail", "z_rail", "contact_angle", "rolling_radius", "A", "B", "gap", "x", "z"]


def assert_same_points(pa, pb):
    assert len(pa) == len(pb)
    for a, b in zip(pa, pb):
        for f in FIELDS:
            assert getattr(a, f) == pytest.approx(getattr(b, f), abs=1e-12, rel=1e-10), f
        assert a.y == pytest.approx(-b.y, abs=1e-12)
        assert a.theta == pytest.approx(b.theta, abs=1e-14)     # same circle angle
        assert np.allclose(a.frame * [1, -1, 1], b.frame, atol=1e-14)   # mirror-image frames


@pytest.mark.parametrize("dy,yaw", [(0.003, 0.0), (0.0062, 0.0), (-0.002, 0.005), (0.006, 0.025)])
def test_mirror_dy_swaps_left_and_right_exactly(seed_wheelset, dy, yaw):
    a = seed_wheelset.contact_geometry(dy, yaw)
    b = seed_wheelset.contact_geometry(-dy, -yaw)
    assert a.roll == pytest.approx(-b.roll, abs=1e-14)
    assert a.zc == pytest.approx(b.zc, abs=1e-14)
    assert_same_points(a.left, b.right)
    assert_same_points(a.right, b.left)


@pytest.mark.parametrize("ws", ["seed_wheelset", "uic_wheelset"])
def test_centred_wheelset_is_symmetric(ws, request):
    cg = request.getfixturevalue(ws).contact_geometry(0.0, 0.0)
    assert cg.rolling_radius_difference == 0.0
    assert cg.roll == 0.0


def test_both_wheels_touch(seed_wheelset):
    for dy in (-0.003, 0.0, 0.0045, 0.007):
        cg = seed_wheelset.contact_geometry(dy, 0.01)
        assert abs(cg.main("left").gap) < 1e-12 and abs(cg.main("right").gap) < 1e-12


def test_contact_moves_to_gauge_corner_as_in_seed_figure4(seed_wheelset):
    """Seed Fig. 4 (S1002CN / CN60 1:40): the patch moves toward the gauge as dy goes -3..7 mm."""
    tab = seed_wheelset.geometry_table(np.arange(-3, 7.5, 1.0) * 1e-3)
    y_rail = tab["y_rail_right"]
    # toward the gauge side (-y): flat within 0.03 mm from -3 to -2 mm, then monotone
    assert np.all(np.diff(y_rail) <= 3e-5) and np.all(np.diff(y_rail[1:]) < 0)
    assert y_rail[0] - y_rail[-1] > 0.015
    assert np.all(np.diff(tab["contact_angle_right"][3:]) > 0)


def test_two_point_contact_before_flange_takes_over(uic_wheelset):
    dys = np.arange(3.0, 8.0, 0.05) * 1e-3
    n_right = []
    on_flange = []
    for dy in dys:
        cg = uic_wheelset.contact_geometry(dy)
        n_right.append(len(cg.right))
        on_flange.append(cg.main("right").contact_angle > np.radians(12))
    n_right, on_flange = np.array(n_right), np.array(on_flange)
    first_two = np.argmax(n_right == 2)
    first_flange = np.argmax(on_flange)
    assert n_right.max() == 2 and on_flange.any()
    assert first_two < first_flange                       # both touch-points seen first
    cg = uic_wheelset.contact_geometry(dys[first_two])
    tread, flange = cg.right
    assert tread.y_wheel > flange.y_wheel                 # tread first, flange second
    assert flange.contact_angle > tread.contact_angle


def cone_wheelset(conicity=0.05, inclination=0.0, r0=0.45):
    """A straight cone on an upright R300 rail: every quantity has a closed form."""
    s = np.linspace(-0.06, 0.05, 2201)
    wheel = from_points("wheel", s, conicity * s, name="cone")
    y = np.linspace(-0.03, 0.03, 1201)
    zr = 0.3 - np.sqrt(0.3 ** 2 - y ** 2)
    yf = np.linspace(0.0301, 0.040, 100)      # gauge/field flanks for the gauge point
    rail = from_points("rail", y, -zr, name="R300")
    rail.outline = (np.r_[-yf[::-1], y, yf], np.r_[-(zr[-1] + 0.5 * (yf[::-1] - 0.03) / 0.0005),
                                                  -zr, -(zr[-1] + 0.5 * (yf - 0.03) / 0.0005)])
    return wrdyn.Wheelset(wheel, rail, gauge=1.435, back_to_back=1.36, nominal_radius=r0,
                          rail_inclination=inclination, gauge_height=0.005)


def test_cone_on_circular_rail_closed_forms():
    g, r0 = 0.05, 0.45
    ws = cone_wheelset(g, 0.0, r0)
    cg = ws.contact_geometry(0.0)
    p = cg.right[0]
    # contact where the rail slope equals the cone's: rail y = -0.3 sin(atan g) (gauge side)
    assert p.y_rail == pytest.approx(-0.3 * np.sin(np.arctan(g)), abs=1e-7)
    assert p.contact_angle == pytest.approx(np.arctan(g), abs=1e-7)
    # B: rail crown 1/R, straight cone 0; A: Meusnier 1/(2 r sqrt(1 + g^2))
    assert p.B == pytest.approx(0.5 / 0.3, rel=1e-5)
    assert p.A == pytest.approx(0.5 / (p.rolling_radius * np.sqrt(1 + g * g)), rel=1e-6)
    # Wickens' closed form for a cone (lateral wheel radius infinite) on a rail of crown
    # radius R: lambda = g (l0 + R g) / (l0 - r0 g), l0 = half the contact-point spacing
    l0 = p.y
    assert ws.equivalent_conicity(0.002) == pytest.approx(g * (l0 + 0.3 * g) / (l0 - r0 * g), rel=3e-3)


def test_gauge_point_placement():
    r = load_rail("UIC60")
    bp, c, (beta, sy, sz) = place_rail(r, 1.435, 0.0, 0.014)
    from scipy.interpolate import PPoly
    Z = PPoly(c, bp)
    yo, zo = r.outline
    g = yo < 0
    y_gp = np.interp(-0.014, zo[g][np.argsort(zo[g])], yo[g][np.argsort(zo[g])])
    assert y_gp + sy == pytest.approx(1.435 / 2, abs=1e-9)
    assert Z(sy) == pytest.approx(0.0, abs=1e-8)              # rail top at Z = 0


def test_kinematic_creepage_matches_seed_eq19(seed_wheelset):
    """Seed eq. 19 is the small-angle form: xi = (1 - R/R0) cos(yaw), eta = -sin(yaw) cos(delta),
    spin = -sin(delta_wheelset)/R0 (delta in wheelset axes = track angle - roll)."""
    r0 = seed_wheelset.nominal_radius
    for dy, yaw in [(0.006, 0.0), (-0.002, 0.005), (0.006, 0.025)]:
        cg = seed_wheelset.contact_geometry(dy, yaw)
        cg.creepages(vx=83.3)
        for side, sgn in (("right", 1.0), ("left", -1.0)):
            p = cg.main(side)
            xi, eta, spin = p.creepage
            psi, roll = sgn * yaw, sgn * cg.roll
            assert xi == pytest.approx((1 - p.rolling_radius / r0) * np.cos(psi), abs=psi ** 2 + 1e-9)
            # exact kinematics adds the vertical motion of a point ahead of the axle (theta)
            assert eta == pytest.approx(-np.sin(psi) * np.cos(p.contact_angle), abs=1e-2 * abs(psi) + 1e-12)
            assert spin == pytest.approx(-np.sin(p.contact_angle - roll) / r0, rel=2e-3, abs=1e-9)


def test_creepage_from_velocities():
    ws = cone_wheelset(0.05)
    cg = ws.contact_geometry(0.0)
    v = 30.0
    p = cg.right[0]
    cg.creepages(vx=v, omega=v / p.rolling_radius)            # rolls freely at the contact radius
    assert p.creepage[0] == pytest.approx(0.0, abs=1e-12)
    cg.creepages(vx=v, vy=0.3)                                 # sliding sideways: eta = vy cos(delta)/v
    assert p.creepage[1] == pytest.approx(0.3 * np.cos(p.contact_angle) / v, rel=1e-9)
    assert cg.left[0].creepage[1] == pytest.approx(-p.creepage[1], rel=1e-9)   # mirrored frame
    cg.creepages(vx=v, yaw_rate=0.1, omega=v / ws.nominal_radius)  # spin gets yaw_rate cos(delta)/v
    base = -np.sin(p.contact_angle) / ws.nominal_radius
    assert p.creepage[2] == pytest.approx(base + 0.1 * np.cos(p.contact_angle) / v, rel=1e-6)


# --- gaps ---------------------------------------------------------------------------------
@pytest.mark.parametrize("dy", [-0.002, 0.0, 0.003, 0.006])
def test_asymmetric_equals_nonelliptic_at_zero_yaw(seed_wheelset, dy):
    p = seed_wheelset.contact_geometry(dy, 0.0).main("right")
    x, y, ha = p.gap_grid("asymmetric", 64, 64, 2e-4)
    _, _, hn = p.gap_grid("nonelliptic", 64, 64, 2e-4)
    centre = np.argmin(np.abs(x))
    assert np.abs(ha[centre] - hn[centre]).max() < 1e-9        # the lateral gap f(y): identical
    # off x = 0 eq. 12 keeps only A(y) x^2: the rest is O(x^4 / R^3) (measured <= 4.4e-8 m)
    assert np.abs(ha - hn).max() < 1e-7


def test_yaw_changes_the_asymmetric_gap(seed_wheelset):
    p = seed_wheelset.contact_geometry(0.006, 0.025).main("right")
    _, _, ha = p.gap_grid("asymmetric", 48, 48, 2e-4)
    _, _, hn = p.gap_grid("nonelliptic", 48, 48, 2e-4)
    assert np.abs(ha - hn).max() > 2e-6
    assert abs(p.theta) > 1e-3 and abs(p.x) > 0.01             # point ahead of the axle (eq. 10)


@pytest.mark.parametrize("dy", [-0.002, 0.003, 0.006])
def test_elliptic_gap_is_second_order_expansion(seed_wheelset, dy):
    p = seed_wheelset.contact_geometry(dy, 0.0).main("right")
    err = []
    for d in (1e-4, 5e-5, 2.5e-5):
        _, _, hn = p.gap_grid("nonelliptic", 5, 5, d)
        _, _, he = p.gap_grid("elliptic", 5, 5, d)
        err.append(np.abs(hn - he).max())
    assert err[0] / err[1] > 6 and err[1] / err[2] > 6         # third-order remainder
    assert err[0] < 0.02 * (p.A + p.B) * (2e-4) ** 2             # << the gap itself


def test_gap_is_zero_at_contact_and_positive_around(seed_wheelset):
    p = seed_wheelset.contact_geometry(0.003, 0.005).main("right")
    x, y, h = p.gap_grid("asymmetric", 41, 41, 2e-4)
    assert abs(h[20, 20]) < 1e-10
    assert h.min() > -1e-10


def test_bad_input_names_argument(seed_wheelset):
    with pytest.raises(wrdyn.WrdynError, match="dy must be finite"):
        seed_wheelset.contact_geometry(float("nan"))
    with pytest.raises(wrdyn.WrdynError, match="yaw"):
        seed_wheelset.contact_geometry(0.0, float("inf"))
    p = seed_wheelset.contact_geometry(0.0).right[0]
    with pytest.raises(wrdyn.WrdynError, match="gap must be one of"):
        p.gap_grid("round")
    with pytest.raises(wrdyn.WrdynError, match="back_to_back must be smaller than gauge"):
        wrdyn.Wheelset(gauge=1.0, back_to_back=1.36)
    # beyond the rail heads is a position, not bad input: no contact, no points
    cg = seed_wheelset.contact_geometry(0.08)
    assert cg.status == 2 and cg.left == [] and cg.right == []
    with pytest.raises(wrdyn.WrdynError, match=r"vx must be in \(0, 1000\] m/s"):
        seed_wheelset.contact_geometry(0.0).creepages(vx=0.0)
