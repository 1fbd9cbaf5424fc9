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


def test_flange_contact_carries_the_wheel_load(rows):
    """At 6.5 mm the right wheel runs on its flange (contact angle 66 deg): CONTACT's normal
    force 15.4 kN carries the 10 kN wheel load together with the lateral creep force."""
    ws, out = rows
    d = next(d for d in out if d["case"] == 14 and d["side"] == "right")
    assert d["angle_ref"] == pytest.approx(1.159, abs=1e-3)
    assert d["F"][0] == pytest.approx(d["F_ref"][0], rel=0.02)
