"""The FMU: fmpy validation and simulation (CS and ME) against its in-process twin
wrdyn.fmu.evaluate (and the twin against wrdyn.solve_contacts), a plain C host through
dlopen, exported symbols, bad input, FMU state, several instances, two builds in one
process, DNV libcosim. The wrappers' conformance under sanitizers: test_fmu_conformance.py."""
import subprocess

import fmpy
import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

import wrdyn
from wrdyn.fmu import evaluate, wheelset_from
from wrdyn.fmu import variables as V
from wrdyn.fmu.hosts import compile_c_host, extract, run_c_host

pytestmark = pytest.mark.slow
REAL_OUT = [n for n, *_ in V.OUTPUTS]
INT_OUT = [n for n, _ in V.INTEGER_OUTPUTS]
CASES = [({"ws.y": 0.003}, {"model": 0}),
         ({"ws.y": 0.006, "ws.yaw": 0.01, "ws.vy": 0.1}, {"model": 2, "gap": 1}),
         ({"ws.y": -0.002, "ws.yaw": -0.004, "load.left": 70e3}, {"model": 3, "mu": 0.3}),
         ({"ws.y": 0.0, "ws.z": -1e-4}, {"model": 1, "normal_mode": 1})]


UIC = dict(wheel="S1002", rail="UIC60", back_to_back=1.360, radius=0.46)   # the default pair
SEED = dict(pair="s1002cn-cn60")                  # the seed paper's pair: not the default


@pytest.fixture(scope="module")
def fmu(contact_fmu):
    return contact_fmu


def unpacked(fmu):
    path, _, d = fmu
    return extract(path, d / "unpacked")


def test_validates(fmu):
    assert validate_fmu(str(fmu[0])) == []


def test_no_python_in_the_binary(fmu):
    so, _, _ = unpacked(fmu)
    defined = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True,
                             text=True, check=True).stdout.split()
    names = [t for t in defined if t.startswith(("fmi2", "Py", "NRT", "numba", "_Py"))]
    assert names and all(n.startswith("fmi2") for n in names)
    undefined = subprocess.run(["nm", "-D", "-u", str(so)], capture_output=True, text=True,
                               check=True).stdout
    for bad in ("Py", "NRT_", "numba", "cblas", "dgemv"):
        assert bad not in undefined, bad
    exported = [t for t in defined if t.startswith("fmi2")]
    assert len(exported) >= 40              # the whole FMI 2.0 CS + ME API


@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
def test_simulate_equals_evaluate(fmu, kind):
    for inputs, params in CASES:
        ref = evaluate(inputs, params)
        start = dict(inputs)
        start.update(params)
        r = fmpy.simulate_fmu(str(fmu[0]), fmi_type=kind, start_time=0.0, stop_time=0.002,
                              output_interval=0.001, start_values=start,
                              output=REAL_OUT + INT_OUT)
        last = r[-1]
        for name in REAL_OUT:
            assert last[name] == pytest.approx(ref[name], rel=1e-12, abs=1e-9), (inputs, name)
        for name in INT_OUT:
            assert last[name] == ref[name], (inputs, name)


def test_twin_carries_the_loads_and_equals_solve_contacts():
    """Each wheel's track-z force is its prescribed load (normal_mode 0; to 1e-4, the vertical
    share of the tangential forces: measured 4.4 N of 70 kN), with different loads left and
    right; and the twin's forces and moments are wrdyn.solve_contacts' on the same wheelset,
    position, loads, friction and model (online geometry), wheel by wheel: for Hertz +
    FASTSIM bit for bit (the FMU's step runs model 1 through the lean chain, int8 model
    code; solve_contacts through the full one)."""
    ws = wheelset_from({})
    for model_id, name in ((1, "hertz-fastsim"), (2, "kp")):
        for y, yaw in ((0.003, 0.0), (-0.002, 0.004), (0.006, 0.01)):
            r = evaluate({"ws.y": y, "ws.yaw": yaw, "load.left": 70e3, "load.right": 90e3},
                         {"model": model_id, "geometry": 0, "mu": 0.4})
            assert abs(r["left.Fz"] - 70e3) <= 1e-4 * 70e3, (name, y, r["left.Fz"])
            assert abs(r["right.Fz"] - 90e3) <= 1e-4 * 90e3, (name, y, r["right.Fz"])
            s = wrdyn.solve_contacts(ws, dy=y, yaw=yaw, vertical_load=[[70e3, 90e3]],
                                     models=(name,), mu=0.4)
            assert s["status"][0, 0].tolist() == [0, 0] and r["status"] == 0
            tol = dict(rel=0.0, abs=0.0) if model_id == 1 else dict(rel=1e-9, abs=1e-6)
            for side, k in (("left", 0), ("right", 1)):
                f, m = s["force"][0, 0, k], s["moment"][0, 0, k]
                for i, ax in enumerate("xyz"):
                    where = (name, y, side, ax)
                    assert r[f"{side}.F{ax}"] == pytest.approx(f[i], **tol), where
                    assert r[f"{side}.M{ax}"] == pytest.approx(m[i], **tol), where
            assert abs(r["right.Fy"]) > 100.0 and abs(r["left.Fx"]) > 1000.0   # not trivially 0


def test_evaluate_is_physical():
    """The twin is the same kernel as the Python API: loads carried, mirror symmetry."""
    a = evaluate({"ws.y": 0.002, "ws.yaw": 0.003})
    b = evaluate({"ws.y": -0.002, "ws.yaw": -0.003})
    assert a["status"] == 0 and a["right.Fn"] > 0
    for f in ("Fx", "Fz", "My", "Fn", "creep_x", "spin"):
        assert a[f"right.{f}"] == pytest.approx(b[f"left.{f}"], rel=1e-9, abs=1e-9), f
    for f in ("Fy", "Mx", "Mz", "y_contact"):
        assert a[f"right.{f}"] == pytest.approx(-b[f"left.{f}"], rel=1e-9, abs=1e-9), f
    assert evaluate({"ws.z": 1e-3}, {"normal_mode": 1})["status"] == 2    # lifted: no contact


def test_c_host_dlopen_1e5_steps(fmu, tmp_path):
    so, res, guid = unpacked(fmu)
    exe = compile_c_host(tmp_path / "c_host")
    rows, ns = run_c_host(exe, so, res, guid, 100_000, 1, 12_500)
    assert len(rows) == 8 and ns > 0
    for _, y, fx, fy, st in rows:
        r = evaluate({"ws.y": y, "ws.yaw": 0.5 * y}, {"model": 1})
        assert fx == pytest.approx(r["right.Fx"], rel=1e-12)
        assert fy == pytest.approx(r["right.Fy"], rel=1e-12)
        assert st == r["status"] == 0


def _slave(fmu, name="a", so=None, integers=None):
    """An initialised FMU2Slave of the built FMU and its value references by name;
    ``integers`` {name: value} are set in initialization mode."""
    so = unpacked(fmu)[0] if so is None else so
    md = fmpy.read_model_description(str(fmu[0]))
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(so.parents[2]),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    if integers:
        s.setInteger([vr[k] for k in integers], list(integers.values()))
    s.exitInitializationMode()
    return s, vr


def test_bad_input_is_fmi2error_not_a_crash(fmu):
    """Bad input: fmi2Error and the error state (good values alone do not bring it back);
    fmi2SetFMUstate to a state taken before does (FMI 2.0 section 2.1.3)."""
    s, vr = _slave(fmu)
    st0 = s.getFMUState()
    s.setReal([vr["ws.y"]], [float("nan")])
    with pytest.raises(FMICallException):
        s.doStep(0.0, 1e-3)
    with pytest.raises(FMICallException):
        s.setReal([vr["ws.y"]], [0.0])                 # not allowed in the error state
    s.setFMUState(st0)
    s.setReal([vr["load.left"]], [-1.0])
    with pytest.raises(FMICallException):
        s.doStep(0.0, 1e-3)
    s.setFMUState(st0)
    s.doStep(0.0, 1e-3)                                # recovers
    assert s.getInteger([vr["status"]])[0] == 0
    s.setReal([vr["ws.z"]], [2e-3])
    s.setInteger([vr["normal_mode"]], [1])
    s.doStep(1e-3, 1e-3)                               # out of contact: ok, zero forces
    assert s.getInteger([vr["status"]])[0] == 2
    assert s.getReal([vr["right.Fz"], vr["left.Fn"]]) == [0.0, 0.0]
    s.freeFMUState(st0)
    s.terminate()
    s.freeInstance()


def test_state_and_instances(fmu):
    a, vr = _slave(fmu, "a")
    b, _ = _slave(fmu, "b")
    out = [vr["right.Fx"], vr["right.Fy"]]
    a.setReal([vr["ws.y"]], [0.003])
    b.setReal([vr["ws.y"], vr["mu"]], [0.003, 0.2])
    a.doStep(0.0, 1e-3)
    b.doStep(0.0, 1e-3)
    fa, fb = a.getReal(out), b.getReal(out)
    assert fa[0] == pytest.approx(evaluate({"ws.y": 0.003})["right.Fx"], rel=1e-12)
    assert fb[0] == pytest.approx(evaluate({"ws.y": 0.003}, {"mu": 0.2})["right.Fx"], rel=1e-12)
    assert abs(fa[0]) > abs(fb[0])
    st = a.getFMUState()
    blob = a.serializeFMUState(st)
    a.setReal([vr["ws.y"]], [-0.003])
    a.doStep(1e-3, 1e-3)
    assert a.getReal(out) != fa
    a.setFMUState(st)
    assert a.getReal(out) == fa
    a.setReal([vr["ws.y"]], [-0.003])
    a.doStep(1e-3, 1e-3)                  # the state's time: the end of the first step
    st2 = a.deSerializeFMUstate(blob)
    a.setFMUState(st2)
    assert a.getReal(out) == fa
    a.freeFMUState(st)
    a.freeFMUState(st2)
    for s in (a, b):
        s.terminate()
        s.freeInstance()


def test_libcosim_runs_it(fmu):
    ce = pytest.importorskip("libcosimpy.CosimExecution")
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    ex = ce.CosimExecution.from_step_size(step_size=int(1e6))       # 1 ms in ns
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu[0]), instance_name="wrdyn"))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    names = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    ex.real_initial_value(idx, names["ws.y"], 0.004)
    assert ex.simulate_until(target_time=int(5e6))
    got = obs.last_real_values(idx, [names["right.Fy"], names["left.Fz"]])
    ref = evaluate({"ws.y": 0.004})
    assert got[0] == pytest.approx(ref["right.Fy"], rel=1e-12)
    assert got[1] == pytest.approx(ref["left.Fz"], rel=1e-12)


def test_two_fmus_with_different_profiles_do_not_interfere(fmu, seed_fmu):
    """Two builds (S1002 on UIC60, S1002CN on CN60: the same modelIdentifier and fmi2*
    symbols) loaded by fmpy in one process, their steps interleaved: each gives
    wrdyn.solve_contacts' forces on its own wheelset (Hertz + FASTSIM, online geometry), and
    their contact points differ."""
    slaves = [_slave(f, name, so=extract(f[0], f[2] / "unpacked")[0],
                     integers={"model": 1, "geometry": 0})
              for f, name in ((fmu, "uic"), (seed_fmu, "cn"))]
    wheelsets = [wheelset_from(UIC), wheelset_from(SEED)]
    forces = ["left.Fx", "left.Fy", "right.Fy", "right.Fz"]
    for k, y in enumerate((0.003, -0.002, 0.005, 0.001)):
        got = []
        for s, vr in slaves:                       # interleaved: uic, cn, uic, cn, ...
            s.setReal([vr["ws.y"], vr["ws.yaw"]], [y, y / 2])
            s.doStep(k * 1e-3, 1e-3)
            got.append(s.getReal([vr[n] for n in forces + ["right.y_contact"]]))
        for g, ws in zip(got, wheelsets):
            r = wrdyn.solve_contacts(ws, dy=y, yaw=y / 2, models=("hertz-fastsim",), mu=0.5)
            f = r["force"][0, 0]
            ref = [f[0, 0], f[0, 1], f[1, 1], f[1, 2]]
            assert g[:4] == [pytest.approx(v, rel=1e-9, abs=1e-6) for v in ref], (k, y)
        assert abs(got[0][4] - got[1][4]) > 1e-4, (k, y)     # contact points > 0.1 mm apart
        assert abs(got[0][2] - got[1][2]) > 10.0, (k, y)      # and their forces differ
    for s, _ in slaves:
        s.terminate()
        s.freeInstance()


def test_cli_build(seed_fmu):
    path, text, _ = seed_fmu
    assert "wrdyn_contact.fmu" in text and "win64:" in text
    md = fmpy.read_model_description(str(path))
    assert "S1002CN on CN60" in md.description and "r0 0.43 m" in md.description
    assert "back-to-back 1.353" in md.description
    names = {v.name: v for v in md.modelVariables}
    assert names["right.Fy"].unit == "N" and names["ws.omega"].unit == "rad/s"
    assert names["status"].type == "Integer" and names["model"].causality == "parameter"


def test_evaluate_runs_on_a_built_fmus_resources(fmu, seed_fmu):
    """evaluate(fmu=...) takes the FMU's own setup (here non-default build options: the seed
    pair) and equals the FMU's step (fmpy) to 1e-12 for three models; the default
    twin is another wheelset (the issue's -1.29 vs -29.68 kN); a bad fmu argument is a
    WrdynError naming it."""
    slave, vr = _slave(seed_fmu, "seed")
    cases = [({"ws.y": 0.006, "ws.yaw": 0.004}, {"model": 1}),
             ({"ws.y": 0.003, "ws.vy": 0.05}, {"model": 0}),
             ({"ws.y": -0.002, "load.left": 70e3}, {"model": 2, "gap": 1})]
    defaults = {n: v for n, _, _, v in V.INPUTS}
    int_defaults = {n: v for n, _, v in V.INTEGER_PARAMETERS}
    for k, (inputs, params) in enumerate(cases):
        twin = evaluate(inputs, params, fmu=seed_fmu[0])
        full, ints = dict(defaults, **inputs), dict(int_defaults, **params)   # every value, each step
        slave.setReal([vr[n] for n in full], list(full.values()))
        slave.setInteger([vr[n] for n in ints], list(ints.values()))
        slave.doStep(k * 1e-3, 1e-3)
        got = slave.getReal([vr[n] for n in REAL_OUT])
        for name, g in zip(REAL_OUT, got):
            assert g == pytest.approx(twin[name], rel=1e-12, abs=1e-9), (inputs, name)
        assert slave.getInteger([vr["status"]]) == [twin["status"]]
    slave.terminate()
    slave.freeInstance()
    seed = evaluate(*cases[0], fmu=seed_fmu[0])
    assert seed == evaluate(*cases[0], **SEED)           # the same setup, by build options
    default = evaluate(*cases[0])
    assert abs(seed["right.Fy"] - default["right.Fy"]) > 1e3      # [N]: another wheelset
    with pytest.raises(wrdyn.WrdynError, match="fmu"):
        evaluate(fmu=seed_fmu[2] / "no-such.fmu")
    with pytest.raises(wrdyn.WrdynError, match="not both"):
        evaluate(fmu=seed_fmu[0], pair="s1002-uic60")


def test_abuse_every_input_and_parameter(fmu, capfd):
    """NaN, +-Inf and out-of-range values in every input and parameter, zero and negative
    speed, loads of 0 and 1e9: fmi2Error with a message naming the variable, and the instance
    recovers (the next good step is ok and equals the twin)."""
    s, vr = _slave(fmu)
    st0 = s.getFMUState()                # each fmi2Error leaves the error state through it
    ints = {n for n, *_ in V.INTEGER_PARAMETERS}
    names = [n for n, *_ in V.INPUTS] + [n for n, *_ in V.REAL_PARAMETERS]
    lo_hi = V.LIMITS
    bad_count = 0
    for name in names + sorted(ints):
        lo, hi = lo_hi[name]
        default = dict((n, v) for n, _, _, v in V.INPUTS + V.REAL_PARAMETERS).get(
            name, dict((n, v) for n, _, v in V.INTEGER_PARAMETERS).get(name))
        values = ([hi + 1, lo - 1, 10 ** 9] if name in ints else
                  [float("nan"), float("inf"), -float("inf"), hi * 10 + 1, lo - 1 - abs(lo)])
        for bad in values:
            if name in ints:
                s.setInteger([vr[name]], [int(bad)])
            else:
                s.setReal([vr[name]], [bad])
            with pytest.raises(FMICallException):
                s.doStep(0.0, 1e-3)
            bad_count += 1
            s.setFMUState(st0)
            if name in ints:
                assert s.getInteger([vr[name]]) == [int(default)]
            else:
                assert s.getReal([vr[name]]) == [default]
            s.doStep(0.0, 1e-3)                      # recovers
            assert s.getInteger([vr["status"]])[0] == 0
            s.setFMUState(st0)
    for speed in (0.0, -30.0):
        s.setReal([vr["ws.vx"]], [speed])
        with pytest.raises(FMICallException):
            s.doStep(0.0, 1e-3)
        s.setFMUState(st0)
    for load in (0.0, 1e9):
        s.setReal([vr["load.left"]], [load])
        with pytest.raises(FMICallException):
            s.doStep(0.0, 1e-3)
        s.setFMUState(st0)
    s.doStep(0.0, 1e-3)
    ref = evaluate()
    assert s.getReal([vr["right.Fy"]])[0] == pytest.approx(ref["right.Fy"], rel=1e-12)
    assert bad_count >= 3 * (len(names) + len(ints))
    log = capfd.readouterr()
    log = log.out + log.err
    for name in names + sorted(ints):              # every message names its variable
        assert f" {name} is " in log, name
    s.terminate()
    s.freeInstance()


def test_call_order_outside_the_state_machine(fmu):
    """FMI 2.0 calls out of order get fmi2Error and put the instance in the error state,
    where only what the standard's tables allow there works; fmi2Reset brings it back."""
    so, res, guid = unpacked(fmu)
    md = fmpy.read_model_description(str(fmu[0]))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(so.parents[2]),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="order")
    s.instantiate()

    def ready():
        s.reset()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()

    def fails(call, *args):
        with pytest.raises(FMICallException):
            call(*args)
        with pytest.raises(FMICallException):        # and the error state refuses a step
            s.doStep(0.0, 1e-3)

    fails(s.doStep, 0.0, 1e-3)                      # before initialisation
    s.reset()
    fails(s.exitInitializationMode)                 # not in initialisation mode
    s.reset()
    fails(s.getReal, [vr["right.Fy"]])              # an output in instantiated
    s.reset()
    assert s.getReal([vr["ws.vx"]]) == [83.3]       # an input there: its start value
    ready()
    fails(s.setupExperiment, None, 0.0)             # only when instantiated
    ready()
    fails(s.enterInitializationMode)                # twice
    ready()
    fails(s.terminate)                              # not in initialisation mode
    for t, h in ((float("nan"), 1e-3), (0.0, -1e-3), (0.0, 0.0), (1e-3, 1e-3)):
        ready()
        s.exitInitializationMode()
        fails(s.doStep, t, h)                       # NaN time, h <= 0, a jump ahead
    ready()
    s.exitInitializationMode()
    s.doStep(0.0, 1e-3)
    s.doStep(1e-3, 1e-3)                            # the next step
    s.terminate()
    fails(s.doStep, 2e-3, 1e-3)                     # after terminate
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 1e-3)
    assert s.getInteger([vr["status"]])[0] == 0
    s.terminate()
    s.freeInstance()


def test_table_geometry_against_online():
    """The FMU's geometry table (parameter geometry 1, the default) against the online solve,
    on the seed pair S1002CN/CN60 (the build this was measured on; on S1002/UIC60 at 6.4 mm,
    -4.2 mrad, flange contact, the difference is 1.66 kN of right.Fy = -265 kN): forces
    within 1 % of the wheel load at table nodes and between them; outside the table
    (|yaw| > 30 mrad) the online solve takes over."""
    for y, yaw in ((0.0, 0.0), (0.0031, 0.0013), (0.0064, -0.0042), (-0.0052, 0.0087),
                   (0.0101, 0.0)):
        a = evaluate({"ws.y": y, "ws.yaw": yaw, "ws.vx": 30.0}, {"model": 1, "geometry": 1}, **SEED)
        b = evaluate({"ws.y": y, "ws.yaw": yaw, "ws.vx": 30.0}, {"model": 1, "geometry": 0}, **SEED)
        for k in ("left.Fx", "left.Fy", "right.Fx", "right.Fy", "right.Fz"):
            assert abs(a[k] - b[k]) < 0.01 * 83.3e3, (y, yaw, k, a[k], b[k])
    a = evaluate({"ws.y": 0.002, "ws.yaw": 0.05}, {"model": 1, "geometry": 1}, **SEED)
    b = evaluate({"ws.y": 0.002, "ws.yaw": 0.05}, {"model": 1, "geometry": 0}, **SEED)
    assert a["right.Fy"] == b["right.Fy"]


def test_directional_derivatives(seed_fmu):
    """fmi2GetDirectionalDerivative against central differences of the FMU's own outputs at
    four times the step (within 2 % of each column's largest entry), against
    evaluate(jacobian=True), and linear in the seed; on the seed pair's build, where this was
    measured (on the default S1002/UIC60 build at ws.y 3 mm the 4x-step differences of
    ws.y's column miss the 2 % bound, up to 9.6 % relative difference on the entries beyond
    it: the forces are less smooth there at that scale)."""
    s, vr = _slave(seed_fmu)
    ins = list(V.JACOBIAN_INPUTS)
    outs = [vr[n] for n in REAL_OUT]
    x0 = {"ws.y": 0.003, "ws.yaw": 0.002, "ws.vx": 30.0, "ws.vy": 0.01}
    s.setInteger([vr["model"]], [1])
    s.setReal([vr[k] for k in x0], list(x0.values()))
    s.doStep(0.0, 1e-3)
    twin = evaluate(x0, {"model": 1}, jacobian=True, **SEED)["jacobian"]
    cols = {}
    for name in ins:
        d = np.array(s.getDirectionalDerivative(outs, [vr[name]], [1.0]))
        cols[name] = d
        h = 4 * V.FD_STEP[name]
        base = dict(x0)
        x = base.get(name, dict((n, v) for n, _, _, v in V.INPUTS)[name])
        fd = []
        for sgn in (1, -1):
            s.setReal([vr[name]], [x + sgn * h])
            fd.append(np.array(s.getReal(outs)))
        s.setReal([vr[name]], [x])
        fd = (fd[0] - fd[1]) / (2 * h)
        scale = np.max(np.abs(fd))
        assert scale > 0, name
        np.testing.assert_allclose(d, fd, rtol=0, atol=0.02 * scale, err_msg=name)
        np.testing.assert_allclose(d, [twin[o][name] for o in REAL_OUT], rtol=1e-9,
                                   atol=1e-9 * scale, err_msg=name)
    # physics: dFy/dvy of the right wheel ~ -f22 / V (Kalker's creep coefficient, ~1e7 N)
    f = cols["ws.vy"][REAL_OUT.index("right.Fy")] * -30.0
    assert 5e6 < f < 2e7
    # a seed along two inputs is the combination of the columns
    both = np.array(s.getDirectionalDerivative(outs, [vr["ws.y"], vr["ws.yaw"]], [1.0, 0.5]))
    comb = cols["ws.y"] + 0.5 * cols["ws.yaw"]
    np.testing.assert_allclose(both, comb, rtol=0, atol=0.02 * np.max(np.abs(comb)))
    # the instance's own outputs are untouched
    assert s.getReal([vr["right.Fy"]])[0] == pytest.approx(
        evaluate(x0, {"model": 1}, **SEED)["right.Fy"], rel=1e-12)
    with pytest.raises(FMICallException):
        s.getDirectionalDerivative(outs, [vr["mu"]], [1.0])       # a parameter: not a known
    with pytest.raises(FMICallException):
        s.terminate()                                 # the error state allows no terminate
    s.freeInstance()


#: the grid models' ws.y column against the frozen 4x-step reference (measured at X0_GRID:
#: KP 2.8 %, exact 9.3 %; every other column within 0.5 %)
WS_Y_TOL = {2: 0.05, 3: 0.12}
X0_GRID = {"ws.y": 0.003, "ws.yaw": 0.002, "ws.vx": 30.0, "ws.vy": 0.01}


@pytest.mark.parametrize("model", [2, 3])
def test_directional_derivatives_freeze_the_grid_models(seed_fmu, model):
    """KP (2) and the exact solver (3): fmi2GetDirectionalDerivative's perturbed evaluations
    reuse the base evaluation's grids, switch choice, KP eps, load path and (exact) solution
    (wrdyn.contact.point_kernels, "Frozen grids"), on the seed pair's build at the point of
    test_directional_derivatives. Checked against central differences at four times the step
    on the same frozen grids (evaluate(fmu=..., jacobian_step=4)), within 2 % of each
    column's largest entry, and equal to the twin's (rtol 1e-9).

    Why that reference: the FMU's own outputs are evaluated on grids resized per position,
    so they jump at the step's scale. Their own differences at h and 4h disagree by 33 %
    (KP, ws.y) and 105 % (exact, load.left), and they cannot check a derivative. Against
    them, the derivative is off by 32.9 % (KP) and 105 % (exact) before the freeze, and by
    28 % and 109 % after. Against the frozen reference, it was off by 6.7 % (KP, ws.y) and
    125 % (exact, ws.y) before the freeze (the mutation: the C wrapper not setting the
    mode).

    The ws.y column is checked within WS_Y_TOL. The frozen KP and exact forces are only
    piecewise smooth in ws.y at the step's scale (1e-5 m): grid nodes enter KP's strips
    with a square-root onset, exact elements enter the contact area and change between
    stick and slip, and the contact point's curvatures change along the profiles. Measured:
    2.8 % (KP) and 9.3 % (exact) here, and 1 % to 30 % over ws.y in +-4 mm. A restored
    FMU state gets its own records: the base evaluation runs again before the perturbed
    ones."""
    s, vr = _slave(seed_fmu)
    ins = list(V.JACOBIAN_INPUTS)
    outs = [vr[n] for n in REAL_OUT]
    s.setInteger([vr["model"]], [model])
    s.setReal([vr[k] for k in X0_GRID], list(X0_GRID.values()))
    s.doStep(0.0, 1e-3)
    twin = evaluate(X0_GRID, {"model": model}, jacobian=True, fmu=seed_fmu[0])["jacobian"]
    ref = evaluate(X0_GRID, {"model": model}, jacobian=True, jacobian_step=4.0,
                   fmu=seed_fmu[0])["jacobian"]
    own = s.getReal(outs)
    cols = {}
    for name in ins:
        d = np.array(s.getDirectionalDerivative(outs, [vr[name]], [1.0]))
        cols[name] = d
        fd = np.array([ref[o][name] for o in REAL_OUT])
        scale = np.max(np.abs(fd))
        assert scale > 0, name
        tol = WS_Y_TOL[model] if name == "ws.y" else 0.02
        np.testing.assert_allclose(d, fd, rtol=0, atol=tol * scale, err_msg=name)
        np.testing.assert_allclose(d, [twin[o][name] for o in REAL_OUT], rtol=1e-9,
                                   atol=1e-9 * scale, err_msg=name)
    assert s.getReal(outs) == own                       # the outputs are untouched
    # a state restored after a step elsewhere: its records are made again (not x1's)
    state = s.getFMUState()
    s.setReal([vr["ws.y"], vr["load.left"]], [0.0015, 75e3])
    s.doStep(1e-3, 1e-3)
    s.setFMUState(state)
    again = np.array(s.getDirectionalDerivative(outs, [vr["load.left"]], [1.0]))
    np.testing.assert_allclose(again, cols["load.left"], rtol=1e-12,
                               atol=1e-12 * np.max(np.abs(again)))
    s.terminate()
    s.freeInstance()


def test_identical_inputs_cost_no_kernel_call(fmu, capfd):
    """Change detection: in a derailed position each kernel call logs its status 5; setting
    the same inputs again and stepping logs nothing new, a new value does."""
    s, vr = _slave(fmu)
    s.setDebugLogging(True, [])
    capfd.readouterr()
    for k in range(5):
        s.setReal([vr["ws.y"], vr["ws.yaw"]], [0.07, 0.0])
        s.doStep(k * 1e-3, 1e-3)
        s.getReal([vr["right.Fy"]])
    log = capfd.readouterr()
    assert (log.out + log.err).count("kernel status 5") == 1
    s.setReal([vr["ws.y"]], [0.0701])
    s.doStep(5e-3, 1e-3)
    log = capfd.readouterr()
    assert (log.out + log.err).count("kernel status 5") == 1
    s.terminate()
    s.freeInstance()


def test_c_host_1e6_steps_keep_their_memory(fmu, tmp_path):
    """A million doSteps (inputs changed every 10th: 1e5 kernel calls) in the plain C host:
    resident memory at the end equals that after the first step within 512 kB."""
    so, res, guid = unpacked(fmu)
    exe = compile_c_host(tmp_path / "c_host")
    rows, ns, (rss0, rss1) = run_c_host(exe, so, res, guid, 1_000_000, 1, 10, rss=True)
    assert rss0 > 0 and abs(rss1 - rss0) < 512, (rss0, rss1)


def test_grid_too_large_is_its_own_status_and_message(fmu, tmp_path, capfd):
    """A fixed dx too fine for the FMU's 64 x 64 KP / exact grid: status 6 "grid too large"
    (the twin), fmi2Error with a message that says so and names dx (fmpy and the C host);
    it was reported as bad input with a message about the loads."""
    r = evaluate({"ws.y": 0.003}, {"model": 2, "dx": 1e-5})
    assert r["status"] == 6 and r["status_text"] == "grid too large"
    assert evaluate({"ws.y": 0.003}, {"model": 2, "dx": 5e-4})["status"] == 0   # fits
    s, vr = _slave(fmu, integers={"model": 2})
    st0 = s.getFMUState()
    s.setReal([vr["dx"]], [1e-5])
    with pytest.raises(FMICallException):
        s.doStep(0.0, 1e-3)
    log = capfd.readouterr()
    log = log.out + log.err
    assert "grid too large: with the fixed dx = 1e-05 m" in log and "load" not in \
        log[log.index("grid too large"):].split("\n")[0]
    s.setFMUState(st0)
    s.doStep(0.0, 1e-3)
    assert s.getInteger([vr["status"]]) == [0]
    s.terminate()
    s.freeInstance()
    so, res, guid = unpacked(fmu)
    exe = compile_c_host(tmp_path / "c_host")
    with pytest.raises(RuntimeError, match=r"c_host exited 4:[\s\S]*grid too large: with the "
                                           r"fixed dx = 1e-05 m"):
        run_c_host(exe, so, res, guid, 10, 2, 5, dx=1e-5, rolling_radius=0.0)


def test_rolling_radius_parameter(fmu, tmp_path):
    """ws.omega = 0 rolls at ws.vx / rolling_radius: 0 is the tape circle (as
    wrdyn.solve_contacts' default), which gives the centred wheelset a longitudinal creepage
    of about (r_c - r0) / r0 at its main point; the centred main point's rolling radius (the
    build's facts) rolls that point free of it. S1002/UIC60 centred touches at two points per
    wheel (tread 3.2 mm from the tape circle, r 0.459907 m, and 7.4 mm toward the flange,
    r 0.460345 m: the 4.2 kN of Fx per wheel at r_c is the second point's creepage): free
    rolling of the wheel (its Fx changes sign) lies between the two points' radii. The twin,
    fmpy and the C host agree; below 0.05 m is bad input."""
    facts = fmu[1]
    r0, rc = facts["nominal_radius"], facts["rolling_radius_centred"]
    assert r0 == pytest.approx(0.46) and abs(rc - r0) > 1e-5      # the default pair's r0
    cg = wrdyn.Wheelset.from_pair("s1002-uic60").contact_geometry(0.0, 0.0)
    radii = sorted(p.rolling_radius for p in cg.right)
    assert len(radii) == 2 and rc == pytest.approx(cg.main("right").rolling_radius, abs=1e-9)
    base = {"ws.y": 0.0, "ws.yaw": 0.0}
    tape = evaluate(base, {"model": 1})
    free = evaluate(base, {"model": 1, "rolling_radius": rc})
    spun = evaluate({**base, "ws.omega": base_vx() / rc}, {"model": 1})
    high = evaluate(base, {"model": 1, "rolling_radius": radii[1]})
    # the tape circle's creepage: |omega r_c - V| / V = |r_c / r0 - 1| on both wheels; the
    # centred rolling radius: zero
    for side in ("left", "right"):
        assert abs(tape[f"{side}.creep_x"]) == pytest.approx(abs(rc / r0 - 1.0), rel=0.05,
                                                             abs=2e-6), side
        assert abs(free[f"{side}.creep_x"]) < 2e-6, free[f"{side}.creep_x"]
        assert abs(tape[f"{side}.Fx"]) > 100.0 and abs(free[f"{side}.Fx"]) > 100.0
        assert free[f"{side}.Fx"] * high[f"{side}.Fx"] < 0.0, side
        for f in ("Fx", "Fy", "creep_x"):
            assert free[f"{side}.{f}"] == pytest.approx(spun[f"{side}.{f}"], rel=1e-12, abs=1e-12)
    with pytest.raises(wrdyn.WrdynError, match="rolling_radius must be 0"):
        evaluate(base, {"rolling_radius": 0.01})
    # fmpy and the C host: the same numbers with the parameter set
    s, vr = _slave(fmu, integers={"model": 1})
    s.setReal([vr["rolling_radius"]], [rc])
    s.doStep(0.0, 1e-3)
    assert s.getReal([vr["right.Fx"]])[0] == pytest.approx(free["right.Fx"], rel=1e-12, abs=1e-9)
    s.setReal([vr["rolling_radius"]], [0.01])
    with pytest.raises(FMICallException):
        s.doStep(1e-3, 1e-3)
    s.freeInstance()                                   # from the error state
    so, res, guid = unpacked(fmu)
    exe = compile_c_host(tmp_path / "c_host")
    rows, _ = run_c_host(exe, so, res, guid, 2, 1, 1, dx=0.0, rolling_radius=rc)
    for _, y, fx, fy, st in rows:
        ref = evaluate({"ws.y": y, "ws.yaw": 0.5 * y}, {"model": 1, "rolling_radius": rc})
        assert st == 0 and fx == pytest.approx(ref["right.Fx"], rel=1e-12, abs=1e-9)


def base_vx():
    return dict((n, v) for n, _, _, v in V.INPUTS)["ws.vx"]
