"""Manchester contact benchmark A-2.2 against CONTACT's reference outputs (geometry, kinematic
creepages, exact forces end to end; benchmarks/manchester_a22.py runs all 21 positions)."""
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
import manchester_a22 as mb  # noqa: E402

pytestmark = pytest.mark.skipif(not mb.PROFILES.exists(),
                                reason=f"needs the benchmark profiles in {mb.PROFILES}")


@pytest.fixture(scope="module")
def rows():
    ws = mb.wheelset()
    # dy 1.0 (tread, right wheel near the tread-to-gauge jump), 3.0, 6.0 (gauge corner),
    # 6.5 (flange, 66 deg), 9.0 mm (flange, two-point wheelset roll)
    return ws, [mb.compare(r, ws) for r in mb.run(ws, cases=[3, 7, 13, 14, 19])]


def test_targets_where_the_contact_is_well_defined(rows):
    ws, out = rows
    good = [d for d in out if d["defined"]]
    assert len(good) == len(out)
    s = mb.summary(good)
    assert s["position"] < 0.5e-3           # at the patch centroid, rail coordinates [m]
    assert s["angle"] < 0.05
    assert s["creepage"] < 0.05
    assert s["force"] < 0.03                # of mu N


# Case 14 (dy 6.5 mm): wrdyn's contact angles against CONTACT's DELTCP(TR) (printed to 1e-4
# rad). Tolerances, twice the measured difference [rad]:
#  "angle": wrdyn's contact point (the geometry's, from the profiles); "angle_c": at its
#    patch's pressure centroid; flange: 1.1528, 1.1526 against 1.1591. That difference is not
#    the reference's print resolution (5e-5) but where the two codes put the point: CONTACT's
#    reference point (the patch's weighted centre) lies 25 um from wrdyn's, where the gauge
#    corner turns the normal by 0.19 rad/mm (4.7 mrad), plus 1.6 mrad between the two codes'
#    smoothing of the same rail points (next tolerance). The profile file itself resolves the
#    flange angle no finer than its points: 0.185 mm apart there, 14 mrad of turn between
#    segments; the tolerance (13 mrad) stays below one such step. Tread: 0.0061, 0.0063
#    against 0.0064.
#  "at_ref": wrdyn's rail profile (as loaded: smoothed, datum converted) at CONTACT's own
#    reference point: flange 1.1575 (1.6 mrad), tread 0.00638 (2e-5, within the print
#    resolution: the tolerance is twice that resolution, 1e-4).
ANGLE_TOL = {"right": {"angle": 0.013, "angle_c": 0.013, "at_ref": 0.0032},
             "left": {"angle": 6e-4, "angle_c": 3e-4, "at_ref": 1e-4}}


@pytest.mark.parametrize("side", ["right", "left"])
def test_contact_angle_against_contact(rows, side):
    ws, out = rows
    d = next(d for d in out if d["case"] == 14 and d["side"] == side)
    got = {"angle": d["angle"], "angle_c": d["angle_c"],
           "at_ref": mb.rail_angle(ws, d["y_rail_ref"])}
    for key, tol in ANGLE_TOL[side].items():
        assert abs(got[key] - d["angle_ref"]) < tol, (side, key, got[key], d["angle_ref"])


def test_flange_contact_carries_the_wheel_load(rows):
    """At 6.5 mm the right wheel runs on its flange (contact angle 66 deg): CONTACT's normal
    force 15.4 kN carries the 10 kN wheel load together with the lateral creep force."""
    ws, out = rows
    d = next(d for d in out if d["case"] == 14 and d["side"] == "right")
    assert d["F"][0] == pytest.approx(d["F_ref"][0], rel=0.02)
