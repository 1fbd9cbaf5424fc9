"""The FMUs in any host (issue 27): both wrappers under AddressSanitizer + UBSan driven by the
C abuse harness fmu/host/abuse.c (call order, pointers, strings, URIs, states, seeds, many
instances), fmpy under a folder with spaces and non-ASCII characters, the model
descriptions' log categories, the resource image's format, and a state soak's memory."""
import shutil
import struct
import subprocess

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from wrdyn.fmu import evaluate, model
from wrdyn.fmu.build import SANITIZE, build, build_dynamics, fnv1a, read_image
from wrdyn.fmu.hosts import compile_abuse_host, extract, run_abuse_host, soak_states

pytestmark = pytest.mark.slow
ODD = "fmu space \u00fc \u4e2d\u6587 \u00e9"          # a space, u-umlaut, CJK, e-acute
CATEGORIES = ["logStatusError", "logStatusWarning", "logStatusDiscard"]


@pytest.fixture(scope="module")
def dynamics_fmu(tmp_path_factory):
    """The wheelset dynamics ME FMU (default build; the kernel compiled once per process, so
    test_fmu_dynamics' build of the same model only links)."""
    d = tmp_path_factory.mktemp("dyn")
    return build_dynamics(d)


def _unzip(fmu, where):
    """Extract an FMU with fmpy; returns (folder, model description)."""
    fmpy.extract(str(fmu), str(where))
    return where, fmpy.read_model_description(str(fmu))


def sanitizer_runtime_missing(tmp):
    """None when gcc's ASan + UBSan runtime links and runs here, else the reason."""
    src = tmp / "probe.c"
    src.write_text("#include <stdlib.h>\nint main(void){char *p = malloc(8); p[0] = 1; "
                   "free(p); return 0;}\n")
    r = subprocess.run(["gcc", *SANITIZE, str(src), "-o", str(tmp / "probe")],
                       capture_output=True, text=True)
    if r.returncode == 0:
        r = subprocess.run([str(tmp / "probe")], capture_output=True, text=True)
    if r.returncode != 0:
        return ("gcc's AddressSanitizer / UBSan runtime is missing (Debian: apt-get install "
                f"libasan8 libubsan1): {r.stderr.strip()[-300:]}")
    return None


def prepare_work(work, cs_res, me_res):
    """The harness's WORK folder: the two images under an odd folder name (links) and six
    broken copies of the contact image."""
    odd = work / "sp ace \u00fc #?%"
    for sub, res in (("cs", cs_res), ("me", me_res)):
        (odd / sub).mkdir(parents=True)
        (odd / sub / "wrdyn_image.bin").symlink_to(res / "wrdyn_image.bin")
    raw = (cs_res / "wrdyn_image.bin").read_bytes()
    bad = {"bad_magic": b"X" + raw[1:],
           "bad_version": raw[:8] + struct.pack("<I", 2) + raw[12:],
           "bad_length": raw[:-8], "bad_extra": raw + b"\0",
           "bad_guid": raw[:32] + bytes([raw[32] ^ 1]) + raw[33:],
           "bad_table": raw[:40] + struct.pack("<Q", 2 ** 62) + raw[48:]}
    for name, data in bad.items():
        (work / name).mkdir()
        (work / name / "wrdyn_image.bin").write_bytes(data)


def test_sanitizer_build_under_the_abuse_harness(contact_fmu, dynamics_fmu, tmp_path):
    """Both wrappers with -fsanitize=address,undefined,float-cast-overflow and LeakSanitizer,
    every case of issue 27: each check passes and the sanitizers report nothing."""
    if shutil.which("gcc") is None:
        pytest.skip("gcc is needed to link the FMU")
    why = sanitizer_runtime_missing(tmp_path)
    if why:
        pytest.skip(why)
    cs_fmu, _ = build(tmp_path / "cs", sanitize=True)          # links only: kernels cached
    me_fmu, me_facts = build_dynamics(tmp_path / "me", sanitize=True)
    cs_dir, cs_md = _unzip(cs_fmu, tmp_path / "cs_x")
    me_dir, me_md = _unzip(me_fmu, tmp_path / "me_x")
    prepare_work(tmp_path / "work", cs_dir / "resources", me_dir / "resources")
    exe = compile_abuse_host(tmp_path / "abuse", len(me_facts["states"]), len(me_facts["outputs"]))
    r = run_abuse_host(exe, "check", cs_dir / "binaries" / "linux64" / "wrdyn_contact.so",
                       cs_dir / "resources", cs_md.guid,
                       me_dir / "binaries" / "linux64" / "wrdyn_dynamics.so",
                       me_dir / "resources", me_md.guid, tmp_path / "work")
    report = r.stdout + r.stderr
    fails = [ln for ln in r.stdout.splitlines() if ln.startswith("FAIL")]
    assert not fails, "\n".join(fails)
    for bad in ("AddressSanitizer", "LeakSanitizer", "runtime error", "UndefinedBehavior"):
        assert bad not in report, report[-6000:]
    assert r.returncode == 0, report[-6000:]
    summary = [ln for ln in r.stdout.splitlines() if ln.startswith("SUMMARY")]
    n = int(summary[0].split()[2])
    assert n >= 190 and summary[0].endswith("failures 0"), summary
    for case in ("bytes of 1e300 refused", "2 J", "seed 1e+303", "file://localhost",
                 "100 kB resource location refused", "50 CS instances", "NULL instance name",
                 "GetStatus NULL value", "pending status: discard", "CS instance: SetTime",
                 "dynamics: SetContinuousStates in event mode refused",
                 "Terminate in initialization mode refused", "DoStep h = 0 refused",
                 "directional derivative in terminated", "categories honoured"):
        assert case in r.stdout, case


def test_fmpy_under_a_folder_with_spaces_and_non_ascii(contact_fmu, dynamics_fmu, tmp_path):
    """fmpy passes Path.as_uri() (percent-escaped UTF-8): both FMUs instantiate and step."""
    root = tmp_path / ODD
    cs_dir, md = _unzip(contact_fmu[0], root / "contact")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(cs_dir),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="odd")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    for k, y in enumerate((0.001, 0.002, 0.003)):
        s.setReal([vr["ws.y"]], [y])
        s.doStep(k * 1e-3, 1e-3)
    got = s.getReal([vr["right.Fy"], vr["left.Fz"]])
    ref = evaluate({"ws.y": 0.003})
    assert got == [pytest.approx(ref[n], rel=1e-12) for n in ("right.Fy", "left.Fz")]
    s.terminate()
    s.freeInstance()
    me_dir, _ = _unzip(dynamics_fmu[0], root / "dynamics")
    r = fmpy.simulate_fmu(str(me_dir), start_values={"y": 3e-3}, stop_time=0.02,
                          solver="Euler", step_size=1e-3, output=["y", "right.Q"])
    assert len(r) >= 20 and np.all(np.isfinite(r["y"]))
    assert r["y"][0] == 3e-3 and r["y"][-1] != 3e-3            # it ran: the wheelset moved
    assert np.all(r["right.Q"] > 50e3)                            # and carried its load


def test_model_descriptions_declare_their_log_categories(contact_fmu, dynamics_fmu):
    for fmu in (contact_fmu[0], dynamics_fmu[0]):
        assert validate_fmu(str(fmu)) == []
        md = fmpy.read_model_description(str(fmu))
        assert [c.name for c in md.logCategories] == CATEGORIES


def test_fmpy_sees_the_state_machine_and_the_log_categories(contact_fmu, tmp_path, capfd):
    """Through fmpy: an unknown log category is an error; after an fmi2Error only what the
    error state allows works (GetReal yes, DoStep no) until fmi2Reset; debug logging on
    logStatusWarning only shows the kernel's status, off it does not."""
    from fmpy.fmi1 import FMICallException
    d, md = _unzip(contact_fmu[0], tmp_path / "x")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(d),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="fsm")
    s.instantiate()
    with pytest.raises(FMICallException):
        s.setDebugLogging(True, ["logNothing"])
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([vr["model"]], [1])                  # Hertz + FASTSIM: a quick derailment
    s.exitInitializationMode()
    s.setDebugLogging(True, ["logStatusWarning"])
    capfd.readouterr()
    s.setReal([vr["ws.y"]], [0.07])                   # derailed: status 5, a warning
    s.doStep(0.0, 1e-3)
    s.setDebugLogging(False, ["logStatusWarning"])
    s.setReal([vr["ws.y"]], [0.0701])
    s.doStep(1e-3, 1e-3)
    log = capfd.readouterr()
    assert (log.out + log.err).count("kernel status 5") == 1
    with pytest.raises(FMICallException):
        s.doStep(5.0, 1e-3)                           # jumps ahead
    assert s.getInteger([vr["status"]]) == [5]        # allowed in the error state
    with pytest.raises(FMICallException):
        s.doStep(2e-3, 1e-3)                          # refused there, even a good step
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 1e-3)
    assert s.getInteger([vr["status"]]) == [0]
    s.terminate()
    s.freeInstance()


def test_resource_image_is_checked_and_sparse(contact_fmu, tmp_path):
    """resources/wrdyn_image.bin: magic, version 1, 40-byte header, the block's length, the
    GUID's hash; it holds the kernel's block bit for bit in a quarter of its bytes."""
    d, md = _unzip(contact_fmu[0], tmp_path / "x")
    path = d / "resources" / "wrdyn_image.bin"
    raw = path.read_bytes()
    block = model()[0]
    assert raw[:8] == b"WRDYNIMG" and struct.unpack("<II", raw[8:16]) == (1, 40)
    assert struct.unpack("<Q", raw[16:24])[0] == block.size
    got, ghash = read_image(path)
    assert ghash == fnv1a(md.guid) != fnv1a(md.guid + " ")
    assert np.array_equal(got.view(np.uint64), block.view(np.uint64))
    assert len(raw) < 0.4 * block.nbytes


def test_state_soak_keeps_its_memory(contact_fmu, tmp_path):
    """500 cycles of fmi2Instantiate, 16 fmi2GetFMUstate never freed by the host, and
    fmi2FreeInstance (a build without sanitizers): resident memory at the end within 1 MB
    of that after the first cycle and after 50 (states left behind would take 16 x 424 B per
    cycle, 3.4 MB; measured: +8 kB). benchmarks/soak_fmu_states.py runs the issue's 1e5."""
    so, _, guid = extract(contact_fmu[0], contact_fmu[2] / "unpacked")
    exe = compile_abuse_host(tmp_path / "abuse", 5, 26, sanitize=False)
    r1, r10, r_end = soak_states(exe, so, so.parents[2] / "resources", guid, 500, 16)
    assert r1 > 0 and r_end - r1 < 1024 and r_end - r10 < 512, (r1, r10, r_end)
