"""`wrdyn paper` reduced run: files, schema, and numbers that a wrong study would not give."""
import json

import numpy as np
import pytest

from wrdyn.cli import main

NORMAL_KEYS = {"dy_mm", "gap", "yaw_mrad", "area_mm2", "pmax_mpa", "length_mm", "width_mm",
               "pressure_peaks", "penetration_um", "Fn_n"}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    assert main(["paper", "--out", str(out), "--reduced", "--workers", "2"]) == 0
    return out, json.loads((out / "summary.json").read_text())


def test_files(run):
    out, _ = run
    for k in range(4, 11):
        png = out / f"fig{k}.png"
        assert png.stat().st_size > 20_000, png
        assert f"fig{k}.png" in (out / "report.md").read_text()


def test_schema_and_numbers(run):
    _, s = run
    assert s["reduced"] is True and s["run_time_s"] > 0
    assert set(s) >= {"normal", "tangential", "wear", "conclusions"}
    gaps = set()
    for row in s["normal"]:
        assert set(row) == NORMAL_KEYS
        gaps.add(row["gap"])
        assert isinstance(row["pressure_peaks"], int) and row["pressure_peaks"] >= 1
        assert row["penetration_um"] > 0 and row["area_mm2"] > 0
        assert np.isfinite([row[k] for k in NORMAL_KEYS - {"gap"}]).all()
    assert gaps == {"elliptic", "nonelliptic", "asymmetric"}
    # the prescribed load is carried (the exact solver's load equation)
    at_load = [r for r in s["normal"] if abs(r["Fn_n"] - 83.3e3) < 1.0]
    assert len(at_load) >= len(s["normal"]) // 2
    # the elliptic gap is Hertz's problem: against Hertz on the point's curvatures A, B.
    # Measured: area +3.2 % (dy -2 mm), +4.0 % (6 mm) (the grid counts whole cells at the
    # edge); pmax 0.02 %, 0.11 %; penetration 0.05 %, 0.13 %
    import wrdyn
    from wrdyn.paper import cases
    mat = wrdyn.Material(E=206e9, nu=0.28)
    for dy in (-2, 6):
        p = cases.wheelset().contact_geometry(dy * 1e-3, 0.0).main("right")
        h = wrdyn.contact.hertz(p.A, p.B, 83.3e3, mat)
        r = next(r for r in s["normal"] if r["dy_mm"] == dy and r["gap"] == "elliptic"
                 and abs(r["Fn_n"] - 83.3e3) < 1.0)
        assert r["area_mm2"] == pytest.approx(h.area * 1e6, rel=0.05), dy
        assert r["pmax_mpa"] == pytest.approx(h.p0 / 1e6, rel=0.0025), dy
        assert r["penetration_um"] == pytest.approx(h.penetration * 1e6, rel=0.0025), dy
    # yaw 25 mrad saturates the lateral creep force: |F| = mu Fn (full slip)
    full = [t for t in s["tangential"] if t["case"] == "tangential" and t["yaw_mrad"] == 25.0]
    assert full and all(abs(np.hypot(t["Fx_n"], t["Fy_n"]) / (0.5 * t["Fn_n"]) - 1) < 0.02
                        for t in full)
    assert all(w["max_depth_m"] > 0 for w in s["wear"])


# The verdict of every claim of the seed paper (An et al. 2019) in the reduced run, pinned: a
# change in any of them must be a visible decision (edit this table and say why in the
# commit). None: the reduced run lacks the cases. False: wrdyn's numbers do not bear the claim
# out under the test written beside it in wrdyn/paper/conclusions.py.
VERDICTS = [
    ("(1) For tread / rail-top contact", True),    # tread 0.8 %, dy 6 mm 8.4 %
    ("(2) The yaw angle matters", True),
    ("(3) The slip along the running direction", False),  # dy +6 / 0 mrad: 14.5 % > 10 %
    ("(4) The elliptic gap gives", True),
    ("(5) The nonelliptic gap agrees", False),     # wear difference at dy 6 / 25 mrad 0.0 %
    ("(3.1) With growing lateral shift", True),
    ("(3.1.1) dy = -2 mm", False),                 # asymmetric 25 mrad length 12.79 of 13.50 mm
    ("(3.1.1) dy = 0:", None),
    ("(3.1.1) dy = 3 mm", None),
    ("(3.1.1) dy = 6 mm", False),                  # one pressure peak at x = 0, not two
    ("(3.1.2) Penetration-force curves", None),
]


def test_conclusions_are_judged(run):
    _, s = run
    cl = s["conclusions"]
    for c in cl:
        assert set(c) == {"claim", "holds", "evidence"}
        assert c["holds"] in (True, False, None) and c["evidence"]
    assert [c["claim"][:len(k)] for c, (k, _) in zip(cl, VERDICTS)] == [k for k, _ in VERDICTS]
    got = [(k, c["holds"]) for c, (k, _) in zip(cl, VERDICTS)]
    assert got == VERDICTS and len(cl) == len(VERDICTS), [
        (k, c["holds"], c["evidence"]) for c, (k, v) in zip(cl, VERDICTS) if c["holds"] != v]
    judged = [c for c in cl if c["holds"] is not None]
    assert all("%" in c["evidence"] or "mm" in c["evidence"] for c in judged)


def test_resume_keeps_the_finished_cases(run):
    """The study's cases sit in OUT/store.sqlite; --resume computes none of them again and
    gives the same numbers."""
    import sqlite3
    out, s = run
    db = out / "store.sqlite"
    with sqlite3.connect(db) as c:
        before = c.execute("SELECT key, finished FROM results WHERE job = 'paper'").fetchall()
    assert len(before) > 20
    assert main(["paper", "--out", str(out), "--reduced", "--workers", "0", "--resume"]) == 0
    with sqlite3.connect(db) as c:
        after = c.execute("SELECT key, finished FROM results WHERE job = 'paper'").fetchall()
    assert sorted(after) == sorted(before)
    s2 = json.loads((out / "summary.json").read_text())
    assert s2["normal"] == s["normal"] and s2["tangential"] == s["tangential"]
