"""solve_contact / solve_wheel / solve_contacts, the nonellipticity switch, `wrdyn contact`."""
import json

import numpy as np
import pytest

import wrdyn
from wrdyn.cli import main
from wrdyn.contact import point_kernels as pk
from wrdyn.contact.point import AUTO_RESOLUTION, GRID_MAX, _cached_workspace, mat_array, thresholds

MAT = wrdyn.Material(E=206e9, nu=0.28)
MU = 0.5
Q = 83.3e3


@pytest.fixture(scope="module")
def uic():
    return wrdyn.Wheelset("S1002", "UIC60", gauge=1.435, back_to_back=1.360, nominal_radius=0.46)


@pytest.fixture(scope="module")
def seed():
    return wrdyn.Wheelset("S1002CN", "CN60", gauge=1.435, back_to_back=1.353, nominal_radius=0.43)


def test_every_model_runs_over_the_range(uic):
    """dy -8..+10 mm, yaw +-25 mrad, two-point contact included: finite forces, and each wheel's
    normal forces carry its load."""
    dys = np.arange(-8, 11, 2) * 1e-3
    dy, yaw = np.meshgrid(dys, [-25e-3, 0.0, 25e-3])
    out = wrdyn.solve_contacts(uic, dy.ravel(), yaw.ravel(), Q,
                               models=("hertz-fastsim", "kp", "exact", "auto"), mu=MU)
    assert (out["n_points"] >= 1).all() and (out["n_points"] == 2).any()
    assert np.isfinite(out["force"]).all() and np.isfinite(out["Fx"]).all()
    ok = out["status"][:, :3] == 0            # hertz-fastsim, kp and auto: always ok
    assert ok[:, :2].all() and (out["status"][:, 3] == 0).all()
    assert (out["status"][:, 2] == 0).all()   # the exact solver converges, flange points too
    # vertical load: normal and creep forces together carry Q, every model, flange contact too
    assert np.allclose(out["force"][..., 2], Q, rtol=2e-4)
    # a position's models share the geometry: same number of points; on the tread at yaw 0
    # their normal forces differ only by the creep forces' small vertical part
    assert (out["n_points"] == out["n_points"][:, :1]).all()
    tread = (np.abs(dy.ravel()) <= 4e-3) & (yaw.ravel() == 0)
    assert np.allclose(out["Fn"][tread, 0], out["Fn"][tread, 1], rtol=0.02)


def test_exact_converges_on_every_seed_point(seed):
    """S1002CN/CN60, dy -8..+10 mm, yaw +-25 mrad, mu 0.3 and 0.5: every point status ok."""
    dy, yaw = np.meshgrid(np.arange(-8, 11, 1) * 1e-3, [-25e-3, 0.0, 25e-3])
    for mu in (0.3, 0.5):
        out = wrdyn.solve_contacts(seed, dy.ravel(), yaw.ravel(), Q, models=("exact",), mu=mu)
        assert (out["status"] == 0).all() and np.isfinite(out["Fx"]).all()


def test_mirror_symmetry(uic):
    dys = np.array([-3e-3, 2e-3, 5e-3])
    yaws = np.array([4e-3, -10e-3, 25e-3])
    a = wrdyn.solve_contacts(uic, dys, yaws, Q, models=("kp", "exact"), mu=MU)
    b = wrdyn.solve_contacts(uic, -dys, -yaws, Q, models=("kp", "exact"), mu=MU)
    for key in ("Fn", "Fx", "Fy", "Mz", "area", "pmax"):
        scale = max(np.abs(a[key]).max(), 1e-30)
        assert np.allclose(a[key][:, 0, 0], b[key][:, 0, 1], atol=1e-7 * scale), key     # kp
    # the exact solver's grid growth reacts to 1e-12 differences of the mirrored geometry (a
    # pressure node exactly on the grid edge): area 1.6 %, creep force 0.2 % of mu N (measured)
    for key in ("Fx", "Fy"):
        assert np.allclose(a[key][:, 1, 0], b[key][:, 1, 1], atol=5e-3 * MU * Q), key
    # Fn carries the load with the creep forces' vertical part, so it inherits their 0.2 %
    assert np.allclose(a["Fn"][:, 1, 0], b["Fn"][:, 1, 1], rtol=1e-5)
    for key in ("area", "pmax"):
        assert np.allclose(a[key][:, 1, 0], b[key][:, 1, 1], rtol=0.03), key
    S = np.array([1.0, -1.0, 1.0])
    assert np.allclose(a["force"][:, 0, 0], b["force"][:, 0, 1] * S, atol=1e-6 * Q)
    assert np.allclose(a["moment"][:, 0, 0], -b["moment"][:, 0, 1] * S, atol=1e-6 * Q)


def test_centred_wheelset_balances(uic):
    out = wrdyn.solve_contacts(uic, 0.0, 0.0, Q, models=("exact",), mu=MU)
    f = out["force"][0, 0]
    assert f[0, 1] == pytest.approx(-f[1, 1], rel=1e-9, abs=1e-9)    # lateral forces cancel
    assert f[0, 0] == pytest.approx(f[1, 0], rel=1e-9, abs=1e-9)


def test_load_split_two_points(uic):
    for dy in np.arange(4.5e-3, 5.3e-3, 0.25e-3):
        cg = uic.contact_geometry(dy, 0.0)
        if len(cg.right) == 2:
            break
    else:
        pytest.fail("no two-point contact found between 4.5 and 5.25 mm")
    fn = wrdyn.contact.normal_forces(cg.right, Q, MAT)
    nz = np.array([p.frame[2, 2] for p in cg.right])
    assert (fn * nz).sum() == pytest.approx(Q, rel=1e-12)
    assert (fn > 0).all()
    # one approach: the Hertz approach of each point plus its gap is the same
    d = [wrdyn.contact.hertz(p.A, p.B, f, MAT).penetration / p.frame[2, 2] + p.gap
         for p, f in zip(cg.right, fn)]
    assert d[0] == pytest.approx(d[1], rel=1e-9)
    w = wrdyn.solve_wheel(cg, "right", Q, mu=MU, model="kp")
    assert w.force[2] == pytest.approx(Q, rel=2e-4)      # creep forces' vertical part included
    assert np.allclose(w.force, sum(r.track_force for r in w.results))


def test_hertz_fastsim_is_hertz_on_the_point(seed):
    cg = seed.contact_geometry(-2e-3, 0.0)
    p = cg.main("right")
    r = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="hertz-fastsim")
    h = wrdyn.contact.hertz(p.A, p.B, Q, MAT)
    assert r.area == pytest.approx(h.area, rel=1e-12)
    assert r.pmax == pytest.approx(h.p0, rel=1e-12)
    assert r.penetration == pytest.approx(h.penetration, rel=1e-12)


# KP's patch area against the exact solver's on the same nonelliptic gap, per shift: twice the
# measured difference (-1.3, -3.8, -8.6 %), and at 6 mm (-20.3 %, KP's virtual penetration on
# the two merging ellipses of the gauge corner) the 25 % it had.
KP_AREA_TOL = {-2e-3: 0.027, 0.0: 0.076, 3e-3: 0.17, 6e-3: 0.25}


def test_seed_cases_models_agree_where_they_should(seed):
    """The seed's four shifts: KP within 3 % of mu N of the exact solution, Hertz-FASTSIM
    within 2 % (at dy = 6 mm too: the 21 % it seemed to miss there was the exact solver's rigid
    slip taken about its offset grid's centre, fixed)."""
    errs = {}
    for dy in (-2e-3, 0.0, 3e-3, 6e-3):
        cg = seed.contact_geometry(dy, 0.0)
        cg.creepages(vx=83.3)
        p = cg.main("right")
        r = {m: wrdyn.solve_contact(p, normal_force=Q, mu=MU, model=m, gap="nonelliptic")
             for m in ("hertz-fastsim", "kp", "exact")}
        ex = r["exact"]
        assert ex.status == "ok" and not ex.info["grid"]["grown"] > 2
        errs[dy] = {m: max(abs(v.Fx - ex.Fx), abs(v.Fy - ex.Fy)) / (MU * Q) for m, v in r.items()}
        assert errs[dy]["kp"] < 0.03, (dy, errs[dy])
        assert abs(r["kp"].area / ex.area - 1) < KP_AREA_TOL[dy], (dy, r["kp"].area / ex.area)
    assert max(e["hertz-fastsim"] for e in errs.values()) < 0.02


def test_auto_reports_choice_and_blend_is_continuous(seed):
    cg = seed.contact_geometry(-2e-3, 0.0)
    cg.creepages(vx=83.3)
    p = cg.main("right")
    r = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="auto")
    assert r.model in ("hertz-fastsim", "kp", "exact")
    parts = r.info["nonellipticity_parts"]
    assert r.nonellipticity == pytest.approx(max(0.2 * parts["asym"], parts["width"],
                                                 parts["curv"]), rel=1e-12)
    # thresholds put this point exactly on t1: half Hertz-FASTSIM, half KP
    thr = thresholds()[0].copy()
    thr[0] = r.nonellipticity
    ws, g, v, grids, grids2 = _cached_workspace(GRID_MAX, GRID_MAX)
    cgp = p._geometry
    pose = np.array(cgp._side_pose("right") + (cgp.zc,))
    wsd = seed
    prof = (wsd._wbp, wsd._wc, wsd._rbp, wsd._rc, wsd.nominal_radius, wsd._eta0)
    out = np.zeros(pk.PO_SIZE)
    args = (p._record, pose, prof, 1, 0, True, Q, *p.creepage, MU, mat_array(MAT), thr,
            np.zeros(2), np.array(AUTO_RESOLUTION), g, v, ws, grids, grids2, out)
    pk.solve_point(*args)
    hf = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="hertz-fastsim")
    kp = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="kp", gap="nonelliptic")
    assert out[pk.PO_WEIGHT] == pytest.approx(0.5, abs=1e-12)
    assert out[pk.PO_FX] == pytest.approx(0.5 * (hf.Fx + kp.Fx), rel=1e-9)
    # moving the measure across the band moves the force smoothly from one model to the other
    fx = []
    for t in np.linspace(r.nonellipticity - 2 * thr[1], r.nonellipticity + 2 * thr[1], 9):
        thr[0] = t
        pk.solve_point(*args)
        fx.append(out[pk.PO_FX])
    assert fx[0] == pytest.approx(kp.Fx, rel=1e-9) and fx[-1] == pytest.approx(hf.Fx, rel=1e-9)
    steps = np.abs(np.diff(fx))
    assert steps.max() < 0.45 * abs(kp.Fx - hf.Fx)


def test_no_contact_is_a_result(seed):
    """At dy = 9 mm the right wheel touches on its flange and has a second, separated point on
    the tread 42 um from its rail (max_gap lists points up to 0.1 mm): pushed in by 1 nm, it
    is a result with status "no contact" and zero forces."""
    cg = seed.contact_geometry(9e-3, 0.0)
    assert len(cg.right) == 2
    far = max(cg.right, key=lambda q: q.gap)
    assert 1e-5 < far.gap < seed.max_gap, far.gap
    r = wrdyn.solve_contact(far, penetration=1e-9, mu=MU, model="kp")
    assert r.status == "no contact" and r.Fn == 0 and r.Fx == 0 and r.Fy == 0


@pytest.mark.parametrize("kwargs, word", [
    (dict(model="fast"), "model"), (dict(gap="round"), "gap"), (dict(mu=-0.1), "mu"),
    (dict(normal_force=-1.0), "normal_force"), (dict(creepage=(np.nan, 0, 0)), "creepage"),
    (dict(dx=0.0), "dx")])
def test_bad_input(seed, kwargs, word):
    p = seed.contact_geometry(0.0, 0.0).main("right")
    base = dict(normal_force=Q, mu=MU)
    base.update(kwargs)
    with pytest.raises(wrdyn.WrdynError, match=word):
        wrdyn.solve_contact(p, **base)


def test_bad_batch_input(seed):
    with pytest.raises(wrdyn.WrdynError, match="dy"):
        wrdyn.solve_contacts(seed, [0.0, np.nan], 0.0)
    with pytest.raises(wrdyn.WrdynError, match="vertical_load"):
        wrdyn.solve_contacts(seed, [0.0], 0.0, vertical_load=-5.0)
    with pytest.raises(wrdyn.WrdynError, match="model"):
        wrdyn.solve_contacts(seed, [0.0], 0.0, models=("exakt",))


def test_cli_contact_json_sweep_and_plot(tmp_path, capsys):
    png = tmp_path / "patch.png"
    assert main(["contact", "--sweep-dy-mm", "-3:7:1", "--model", "kp", "--json",
                 "--plot", str(png)]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert len(rows) == 11 and [r["dy"] for r in rows][0] == pytest.approx(-3e-3)
    for r in rows:
        assert set(r) >= {"left", "right", "left_wheel", "right_wheel"}
        assert r["right_wheel"]["force"][2] == pytest.approx(83.3e3, rel=2e-4)
    assert png.stat().st_size > 10_000
    assert main(["contact", "--dy-mm", "3", "--yaw-mrad", "5"]) == 0
    text = capsys.readouterr().out
    assert "Fn[kN]" in text and "right" in text
    assert main(["contact", "--load-kn", "-1"]) == 2


def test_pressure_centroid(uic):
    """A Hertz patch's centroid is its centre; an asymmetric flange-root patch's lies off the
    point toward where the patch extends."""
    x = (np.arange(20) - 9.5) * 4e-4
    gap = 0.5 * x[:, None] ** 2 + 0.8 * x[None, :] ** 2
    r = wrdyn.contact.solve_patch(gap, 4e-4, 4e-4, MAT, normal_force=Q, model="kp")
    assert np.allclose(r.pressure_centroid, (0.0, 0.0), atol=1e-9)
    cg = uic.contact_geometry(1e-3, 0.0)
    r = wrdyn.solve_contact(cg.right[0], normal_force=Q, mu=MU, model="exact")
    yc = r.pressure_centroid[1]
    lo, hi = r.y[r.pressure > 0].min(), r.y[r.pressure > 0].max()
    assert lo < yc < hi and abs(yc) > 1e-5


def test_switch_without_kp_tier_blends_hertz_and_exact(seed):
    """t2 = t1 (the calibrated switch has no KP band): across the band the force moves from
    the Hertz tier to the exact solver continuously, with no KP in between."""
    cg = seed.contact_geometry(-2e-3, 0.0)
    cg.creepages(vx=83.3)
    p = cg.main("right")
    ne = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="auto").nonellipticity
    hz = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="hertz-fastsim", tangential="fastrip")
    from wrdyn.contact.point import thresholds as rec
    tier = rec()[1]["resolution"]        # auto's exact tier (issue 23)
    ex = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="exact", cells=tier["exact"],
                             exact_grid=tier["exact_grid"],
                             exact_discretisation=tier["exact_discretisation"])
    fx, models = [], set()
    for t in np.linspace(ne - 0.02, ne + 0.02, 9):
        r = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="auto",
                                thresholds=(t, 0.01, t, 0.01), tangential="fastrip")
        fx.append(r.Fx)
        models.add(r.model)
    assert models <= {"hertz-fastsim", "exact"}
    assert fx[0] == pytest.approx(ex.Fx, rel=1e-9) and fx[-1] == pytest.approx(hz.Fx, rel=1e-9)
    assert np.abs(np.diff(fx)).max() < 0.45 * abs(ex.Fx - hz.Fx)


def test_calibrated_tangential_models_apply_to_auto_only(seed):
    """solve_contacts batches mix models: the switch's calibrated tangential model (a strip
    theory) reaches auto's Hertz tier, while an explicitly chosen hertz-fastsim stays FASTSIM."""
    from wrdyn.contact.point import thresholds as rec
    calibrated = rec()[1]["tangential"]["hertz"]
    assert calibrated.startswith("carter-strips")
    cg = seed.contact_geometry(-1e-3, 0.0)
    cg.creepages(vx=83.3)
    p = cg.main("right")
    fs = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="hertz-fastsim")
    fr = wrdyn.solve_contact(p, normal_force=Q, mu=MU, model="hertz-fastsim", tangential=calibrated)
    assert abs(fs.Fx - fr.Fx) > 1e-3 * MU * Q          # the two tangential models differ here
    w = wrdyn.contact.solve_contacts(seed, -1e-3, 0.0, vertical_load=Q, mu=MU,
                                     models=("hertz-fastsim", "auto"), vx=83.3)
    right = 1
    for mi, model, tang in ((0, "hertz-fastsim", "fastsim"), (1, "auto", None)):
        fn = float(w["Fn"][0, mi, right, 0])
        r_fs = wrdyn.solve_contact(p, normal_force=fn, mu=MU, model=model, tangential=tang)
        other = wrdyn.solve_contact(p, normal_force=fn, mu=MU, model=model,
                                    tangential="fastsim" if tang is None else calibrated)
        got = float(w["Fx"][0, mi, right, 0])
        assert abs(got - r_fs.Fx) < 0.1 * abs(got - other.Fx), model
