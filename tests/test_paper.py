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
    # Hertz-like tread patch at dy = -2 mm: ~100-130 mm2 at ~1.1-1.2 GPa (cf. Hertz on A, B)
    r = next(r for r in s["normal"] if r["dy_mm"] == -2 and r["gap"] == "elliptic")
    assert 90 < r["area_mm2"] < 140 and 1000 < r["pmax_mpa"] < 1300
    # yaw 25 mrad saturates the lateral creep force: |F| = mu Fn (full slip)
    full = [t for t in s["tangential"] if t["case"] == "tangential" and t["yaw_mrad"] == 25.0]
    assert full and all(abs(np.hypot(t["Fx_n"], t["Fy_n"]) / (0.5 * t["Fn_n"]) - 1) < 0.02
                        for t in full)
    assert all(w["max_depth_m"] > 0 for w in s["wear"])


def test_conclusions_are_judged(run):
    _, s = run
    cl = s["conclusions"]
    assert len(cl) >= 5 + 5
    for n, c in enumerate(cl[:5], start=1):
        assert c["claim"].startswith(f"({n})")
    for c in cl:
        assert set(c) == {"claim", "holds", "evidence"}
        assert c["holds"] in (True, False, None) and c["evidence"]
    judged = [c for c in cl if c["holds"] is not None]
    assert len(judged) >= 6                    # the reduced run still judges most claims
    assert any("%" in c["evidence"] for c in judged)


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
