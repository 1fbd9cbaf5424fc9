"""The wheelset and bogie dynamics as Model Exchange FMUs (wrdyn fmu build --model ...):
fmpy validates them and integrates them, and they follow wrdyn.dynamics.simulate."""
import shutil

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy.validation import validate_fmu  # noqa: E402

from wrdyn import dynamics as dyn  # noqa: E402
from wrdyn.cli import main  # noqa: E402
from wrdyn.fmu import wheelset_from  # noqa: E402
from wrdyn.fmu.dynamics_me import derivatives, me_model  # noqa: E402

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def wheelset_fmu(tmp_path_factory):
    if shutil.which("gcc") is None:
        pytest.skip("gcc is needed to link the FMU")
    d = tmp_path_factory.mktemp("me")
    assert main(["fmu", "build", "--model", "wheelset", "--out", str(d)]) == 0
    return d / "wrdyn_dynamics.fmu"


def test_validates_and_lists_its_states(wheelset_fmu):
    assert validate_fmu(str(wheelset_fmu)) == []
    md = fmpy.read_model_description(str(wheelset_fmu))
    assert md.coSimulation is None and md.modelExchange is not None
    names = [v.name for v in md.modelVariables]
    assert names[:6] == ["speed", "y", "yaw", "vy", "vyaw", "s"]
    assert [u.variable.name for u in md.derivatives] == ["der(y)", "der(yaw)", "der(vy)", "der(vyaw)", "der(s)"]
    assert {"left.Fy", "right.Q", "z_contact"} <= set(names)


def test_twin_is_the_native_right_hand_side():
    """The block kernel (what the binary runs) gives the native rhs bit for bit."""
    from wrdyn.dynamics.equations import rhs
    from wrdyn.dynamics.simulate import system
    m = me_model("wheelset", wheelset_from({}))
    x = np.array([3e-3, -1e-3, 0.01, 0.02, 5.0])
    dx, rec, st = derivatives(m, x, 30.0)
    S, n = system(m, 30.0, 1.0, dyn.Track(), warm_start=False)
    d2, r2 = np.zeros(n), np.zeros_like(rec)
    rhs(0.0, x, S, d2, r2)
    assert st == 0 and np.array_equal(dx, d2) and np.array_equal(rec, r2)


def test_fmpy_integrates_it_like_the_native_simulation(wheelset_fmu):
    r = fmpy.simulate_fmu(str(wheelset_fmu), start_values={"y": 3e-3, "speed": 30.0},
                          stop_time=0.3, solver="CVode", relative_tolerance=1e-8,
                          output_interval=1e-3, output=["y", "yaw", "right.Fy", "left.Q"])
    m = me_model("wheelset", wheelset_from({}))
    n = dyn.simulate(m, speed=30.0, t_end=0.3, initial={"y": 3e-3}, method="dopri5", rtol=1e-8,
                     dt_out=1e-3)
    for ch in ("y", "yaw"):
        ref = np.interp(r["time"], n.t, n[ch])
        assert np.max(np.abs(r[ch] - ref)) <= 0.01 * np.max(np.abs(ref)), ch
    # the wheel loads carry the axle load (the constraint's balance)
    q = np.interp(r["time"], n.t, n["left.Q"])
    assert np.allclose(r["left.Q"], q, rtol=0.01)


def test_bad_speed_is_an_error_not_a_crash(wheelset_fmu):
    from fmpy.fmi1 import FMICallException
    with pytest.raises(FMICallException):
        fmpy.simulate_fmu(str(wheelset_fmu), start_values={"speed": float("nan")}, stop_time=0.01,
                          solver="Euler", step_size=1e-3)
