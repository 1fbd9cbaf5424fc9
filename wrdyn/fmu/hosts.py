"""Helpers that drive a built FMU from outside Python's process: the plain C host
(``fmu/host/c_host.c``), for the tests and benchmarks/bench_fmu.py."""
import subprocess
import zipfile
from pathlib import Path

from . import variables as V
from .build import MODEL_ID, SOURCES, fmi_headers, run


def value_refs():
    """Value references the C host needs, by the FMU's numbering."""
    rv, iv = V.value_references()
    return {"VR_Y": rv["ws.y"], "VR_YAW": rv["ws.yaw"], "VR_FX": rv["right.Fx"],
            "VR_FY": rv["right.Fy"], "VR_STATUS": iv["status"], "VR_MODEL": iv["model"],
            "VR_GEOMETRY": iv["geometry"]}


def extract(fmu, where):
    """Unzip the FMU (once: never over a binary that may be loaded); returns (binary path,
    resources URI, GUID)."""
    where = Path(where)
    if not (where / "modelDescription.xml").exists():
        with zipfile.ZipFile(fmu) as z:
            z.extractall(where)
    import fmpy
    guid = fmpy.read_model_description(str(fmu)).guid
    return where / "binaries" / "linux64" / f"{MODEL_ID}.so", (where / "resources").as_uri(), guid


def compile_c_host(exe):
    defs = [f"-D{k}={v}" for k, v in value_refs().items()]
    run(["gcc", "-O2", f"-I{fmi_headers()}", *defs, str(SOURCES / "host" / "c_host.c"), "-o",
         str(exe), "-ldl"])
    return exe


def run_c_host(exe, so, resources, guid, steps, model, every, geometry=None, rss=False):
    """Run the host; returns ([(step, y, Fx, Fy, status), ...], ns per step), and with rss the
    host's resident memory [kB] after the first step and at the end. geometry: 0 online,
    1 table (None: the FMU's default)."""
    cmd = [str(exe), str(so), resources, guid, str(steps), str(model), str(every)]
    if geometry is not None:
        cmd.append(str(int(geometry)))
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
    if r.returncode != 0:
        raise RuntimeError(f"c_host exited {r.returncode}: {r.stderr}")
    rows, ns, mem = [], None, None
    for line in r.stdout.splitlines():
        f = line.split()
        if f[0] == "P":
            rows.append((int(f[1]), float(f[2]), float(f[3]), float(f[4]), int(f[5])))
        elif f[0] == "T":
            ns = float(f[1])
        elif f[0] == "R":
            mem = (int(f[1]), int(f[2]))
    return (rows, ns, mem) if rss else (rows, ns)
