"""Build the FMU: numba cfunc -> LLVM IR -> llvmlite object -> C FMI 2.0 wrapper -> .fmu.

The route of architecture.md ("FMU route"): the kernel is exposed through ``numba.cfunc``
(pointers to the input, parameter and output vectors and the memory block), its LLVM IR is
compiled by llvmlite for generic x86-64 (PIC) with the function renamed to ``wrdyn_step``,
and linked with ``fmu/wrdyn_fmu.c`` into ``binaries/linux64/wrdyn_contact.so`` that exports
only ``fmi2*``. Symbols the IR declares for numba's error paths (Python C-API, NRT) get hidden
stubs; ``--no-undefined`` proves nothing else is missing. Profiles, Kalker's table and the
workspace's initial image go to ``resources/wrdyn_image.bin`` (:func:`write_image`: a checked
header, then only the block's nonzero runs).

A process keeps each compiled kernel (by build options), so that a second build of the same
model (another folder, or ``sanitize=True``: the wrappers under AddressSanitizer and UBSan,
for tests/test_fmu_conformance.py) only links.
"""
import hashlib
import re
import shutil
import struct
import subprocess
import tempfile
import uuid
import zipfile
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from ..errors import WrdynError
from . import variables as V

MODEL_ID = "wrdyn_contact"
ROOT = Path(__file__).resolve().parents[2]
SOURCES = ROOT / "fmu"
LIBM = {"sqrt", "asinh", "atan2", "hypot", "atan", "asin", "acos", "exp", "log", "pow", "sin",
        "cos", "tan", "sinh", "cosh", "tanh", "acosh", "atanh", "floor", "ceil", "fmod", "log1p",
        "expm1", "cbrt", "round", "trunc", "memset", "memcpy", "memmove", "erf", "erfc"}
#: the wrappers' C files and the headers they include (copied to the FMU's sources/)
HEADERS = ("wrdyn_image.h", "wrdyn_fsm.h", "wrdyn_uri.h")
#: gcc flags of a sanitizer build (tests): AddressSanitizer, LeakSanitizer, UBSan (with
#: float-cast-overflow, which gcc leaves out of "undefined"), no recovery
SANITIZE = ["-fsanitize=address,undefined,float-cast-overflow", "-fno-sanitize-recover=all",
            "-fno-omit-frame-pointer", "-g", "-O1"]
IMAGE_MAGIC = b"WRDYNIMG"
IMAGE_VERSION = 1
IMAGE_HEADER = 40
#: the model descriptions' <LogCategories> (fmu/wrdyn_fsm.h: LOG_NAMES, in that order)
LOG_CATEGORIES = [
    ("logStatusError", "why a call answered fmi2Error (on unless switched off by "
                       "fmi2SetDebugLogging)"),
    ("logStatusWarning", "a kernel status other than ok that still answers fmi2OK: not "
                         "converged, no contact, patch at grid edge, derailed (debug logging)"),
    ("logStatusDiscard", "why a status query answered fmi2Discard (debug logging)")]
_COMPILED = {}


def fnv1a(text):
    """64-bit FNV-1a of a string (the wrappers' wrdyn_hash): binds images to a build's GUID."""
    h = 14695981039346656037
    for b in text.encode():
        h = ((h ^ b) * 1099511628211) % (1 << 64)
    return h


def image_segments(block, gap=512):
    """(offset, count) runs of the block's nonzero doubles (bitwise: -0.0 is kept), joined
    across zero gaps shorter than ``gap`` doubles."""
    bits = np.ascontiguousarray(block, dtype=np.float64).view(np.uint64)
    nz = np.flatnonzero(bits)
    if nz.size == 0:
        return []
    cut = np.flatnonzero(np.diff(nz) > gap)
    starts = np.r_[nz[0], nz[cut + 1]]
    ends = np.r_[nz[cut], nz[-1]] + 1
    return [(int(a), int(b - a)) for a, b in zip(starts, ends)]


def write_image(block, path, guid):
    """resources/wrdyn_image.bin (fmu/wrdyn_image.h): header "WRDYNIMG", version, header
    length, the block's length in doubles, the number of segments and the GUID's hash; the
    segment table (offset, count); the segments' doubles. Little-endian."""
    block = np.ascontiguousarray(block, dtype=np.float64)
    segs = image_segments(block)
    with open(path, "wb") as f:
        f.write(IMAGE_MAGIC + struct.pack("<IIQQQ", IMAGE_VERSION, IMAGE_HEADER, block.size,
                                          len(segs), fnv1a(guid)))
        for off, cnt in segs:
            f.write(struct.pack("<QQ", off, cnt))
        for off, cnt in segs:
            f.write(block[off:off + cnt].astype("<f8").tobytes())
    return segs


def read_image(path):
    """(block, GUID hash) of an image file: the inverse of :func:`write_image` (tests)."""
    raw = Path(path).read_bytes()
    if raw[:8] != IMAGE_MAGIC:
        raise WrdynError(f"{path} is not a wrdyn image")
    version, head, n, nseg, ghash = struct.unpack("<IIQQQ", raw[8:IMAGE_HEADER])
    table = np.frombuffer(raw, "<u8", 2 * nseg, IMAGE_HEADER).reshape(-1, 2)
    data = np.frombuffer(raw, "<f8", offset=IMAGE_HEADER + 16 * nseg)
    block, at = np.zeros(n), 0
    for off, cnt in table:
        block[off:off + cnt] = data[at:at + cnt]
        at += cnt
    return block, ghash


LAYOUT_FILE = "wrdyn_layout.json"


def write_layout(path, guid, kernel):
    """resources/wrdyn_layout.json: what :func:`wrdyn.fmu.evaluate` (``fmu=``) needs to run
    the FMU's own image in-process: the GUID, the build options (the seven wheelset values),
    the image's layout (specs, template) and the variable names it was built for."""
    import json
    rec = {"guid": guid, "build_options": kernel["options"],
           "specs": [[int(o), d, [int(n) for n in sh]] for o, d, sh in kernel["specs"]],
           "template": kernel["template"],
           "inputs": [n for n, *_ in V.INPUTS],
           "parameters": [n for n, *_ in V.REAL_PARAMETERS + V.INTEGER_PARAMETERS],
           "outputs": [n for n, *_ in V.OUTPUTS] + [n for n, _ in V.INTEGER_OUTPUTS]}
    Path(path).write_text(json.dumps(rec, indent=1))


def fmi_headers():
    import fmpy
    d = Path(fmpy.__file__).parent / "c-code"
    if not (d / "fmi2Functions.h").exists():
        raise WrdynError(f"FMI 2.0 headers not found in {d}")
    return d


def kernel_ir(block, step):
    """LLVM IR of the cfunc wrapping block_step, and its symbol name."""
    from numba import carray, cfunc, types
    n_in, n_par, n_out, nmem = V.N_IN, V.N_PAR, V.N_OUT, int(block.shape[0])
    p = types.CPointer(types.float64)

    @cfunc(types.int64(p, p, p, p), error_model="numpy", nogil=True)
    def wrdyn_step(pin, ppar, pout, pmem):
        return step(carray(pin, (n_in,)), carray(ppar, (n_par,)), carray(pout, (n_out,)),
                    carray(pmem, (nmem,)))
    return wrdyn_step.inspect_llvm(), wrdyn_step.native_name


def compile_object(ir, native_name, path, triple=None, symbol="wrdyn_step"):
    """Compile the IR to an object file with the cfunc renamed to ``symbol``."""
    import llvmlite.binding as llvm
    llvm.initialize_native_target()
    llvm.initialize_native_asmprinter()
    mod = llvm.parse_assembly(ir)
    if triple:
        mod.triple = triple
    fn = mod.get_function(native_name)
    fn.name = symbol
    mod.verify()
    target = llvm.Target.from_triple(mod.triple)
    tm = target.create_target_machine(cpu="x86-64", features="", opt=2, reloc="pic",
                                      codemodel="default")
    Path(path).write_bytes(tm.emit_object(mod))
    return mod


def stubs_source(ir):
    """Hidden stubs for what the IR declares besides libm and the reshape helper."""
    funcs = set(re.findall(r"^declare [^@]*@([A-Za-z_][\w.]*)\(", ir, re.M))
    datas = set(re.findall(r"^@([A-Za-z_]\w*) = external global", ir, re.M))
    funcs = {f for f in funcs if not f.startswith("llvm.") and f not in LIBM
             and f != "numba_attempt_nocopy_reshape"}
    lines = ["/* generated by wrdyn.fmu.build: numba error-path symbols, never reached */"]
    for f in sorted(funcs):
        lines.append(f'__attribute__((visibility("hidden"))) void *{f}(void) {{ return 0; }}')
    for d in sorted(datas):
        lines.append(f'__attribute__((visibility("hidden"))) char {d}[64];')
    return "\n".join(lines) + "\n", sorted(funcs), sorted(datas)


def _c_array(name, ctype, values):
    return f"static const {ctype} {name}[] = {{{', '.join(values)}}};"


def config_header(guid, nmem, freeze_at):
    """wrdyn_config.h; freeze_at: the freeze mode's offset in the block (layout.freeze_offset)."""
    from ..contact.point_kernels import FZ_FROZEN, FZ_RECORD
    inp, par = _defaults()
    names = ", ".join(f'"{n}"' for n, *_ in V.INPUTS)
    par_names = ", ".join(f'"{n}"' for n, *_ in V.REAL_PARAMETERS + V.INTEGER_PARAMETERS)
    in_lo, in_hi, par_lo, par_hi = V.limit_vectors()
    idx = {n: i for i, (n, *_) in enumerate(V.INPUTS)}
    return "\n".join([
        "/* generated by wrdyn.fmu.build */",
        f"#define N_IN {V.N_IN}", f"#define N_PAR {V.N_PAR}",
        f"#define N_RPAR {len(V.REAL_PARAMETERS)}", f"#define N_OUT {V.N_OUT}",
        f"#define N_ROUT {len(V.OUTPUTS)}", f"#define NMEM {nmem}",
        f"#define MEM_FREEZE {int(freeze_at)}",
        f"#define FZ_RECORD {FZ_RECORD!r}", f"#define FZ_FROZEN {FZ_FROZEN!r}",
        f'#define WRDYN_GUID "{guid}"',
        f"#define IN_LOAD_LEFT {idx['load.left']}", f"#define IN_LOAD_RIGHT {idx['load.right']}",
        f"#define PAR_DX {[n for n, *_ in V.REAL_PARAMETERS].index('dx')}",
        f"#define PAR_RROLL {[n for n, *_ in V.REAL_PARAMETERS].index('rolling_radius')}",
        _c_array("IN_START", "double", [repr(float(v)) for v in inp]),
        _c_array("PAR_START", "double", [repr(float(v)) for v in par]),
        _c_array("IN_LO", "double", [repr(v) for v in in_lo]),
        _c_array("IN_HI", "double", [repr(v) for v in in_hi]),
        _c_array("PAR_LO", "double", [repr(v) for v in par_lo]),
        _c_array("PAR_HI", "double", [repr(v) for v in par_hi]),
        _c_array("FD_STEP", "double", [repr(V.FD_STEP[n]) for n, *_ in V.INPUTS]),
        f"static const char *IN_NAMES[] = {{{names}}};",
        f"static const char *PAR_NAMES[] = {{{par_names}}};", ""])


def freeze_offset(specs, template):
    from .layout import freeze_offset as at
    return at(specs, template)


def _defaults():
    from . import default_vectors
    return default_vectors()


def real(name, vr, causality, variability, unit, desc, start=None, initial=None,
         derivative=None):
    """One Real ScalarVariable of a model description (unit "1" or None: no unit)."""
    attrs = f'name="{escape(name)}" valueReference="{vr}" causality="{causality}" ' \
            f'variability="{variability}"' + (f' initial="{initial}"' if initial else "") + \
            f' description="{escape(desc)}"'
    s = f' start="{start!r}"' if start is not None else ""
    u = f' unit="{unit}"' if unit and unit != "1" else ""
    d = f' derivative="{derivative}"' if derivative is not None else ""
    return f"    <ScalarVariable {attrs}>\n      <Real{u}{s}{d}/>\n    </ScalarVariable>"


def log_categories_xml():
    """The <LogCategories> element of both model descriptions."""
    rows = "\n".join(f'    <Category name="{n}" description="{escape(d)}"/>'
                     for n, d in LOG_CATEGORIES)
    return f"  <LogCategories>\n{rows}\n  </LogCategories>"


def model_description(guid, build_info):
    outputs = []

    rv, iv = V.value_references()
    entries = []
    for n, u, d, s in V.INPUTS:
        entries.append(real(n, rv[n], "input", "continuous", u, d, float(s)))
    for n, u, d, s in V.REAL_PARAMETERS:
        entries.append(real(n, rv[n], "parameter", "tunable", u, d, float(s)))
    for n, u, d in V.OUTPUTS:
        entries.append(real(n, rv[n], "output", "continuous", u, d))
        outputs.append(len(entries))
    for n, d, s in V.INTEGER_PARAMETERS:
        entries.append(f'    <ScalarVariable name="{n}" valueReference="{iv[n]}" causality="parameter" '
                       f'variability="tunable" description="{escape(d)}">\n'
                       f'      <Integer start="{int(s)}"/>\n    </ScalarVariable>')
    for n, d in V.INTEGER_OUTPUTS:
        entries.append(f'    <ScalarVariable name="{n}" valueReference="{iv[n]}" causality="output" '
                       f'variability="discrete" description="{escape(d)}">\n'
                       f'      <Integer/>\n    </ScalarVariable>')
        outputs.append(len(entries))
    vars_xml = "\n".join(entries)
    units = sorted({u for _, u, *_ in V.INPUTS + V.OUTPUTS} | {u for _, u, _, _ in V.REAL_PARAMETERS})
    units_xml = "\n".join(f'    <Unit name="{u}"/>' for u in units if u != "1")
    outs = "\n".join(f'      <Unknown index="{i}"/>' for i in outputs)
    desc = escape("wrdyn wheel-rail contact: " + build_info)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_ID}" guid="{guid}"
  description="{desc}" generationTool="wrdyn" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="{MODEL_ID}" canGetAndSetFMUstate="true"
    canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="{MODEL_ID}" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
{units_xml}
  </UnitDefinitions>
{log_categories_xml()}
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
{vars_xml}
  </ModelVariables>
  <ModelStructure>
    <Outputs>
{outs}
    </Outputs>
    <InitialUnknowns>
{outs}
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def run(cmd, cwd=None):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        raise WrdynError(f"{' '.join(map(str, cmd))} failed:\n{r.stdout}\n{r.stderr}")
    return r.stdout


def _contact_kernel(build_options, log):
    """The contact kernel compiled once per process and build options: {ir, native, guid,
    block, obj (the object file's bytes)}."""
    from . import model, resolved_options
    key = ("contact", tuple(sorted(resolved_options(build_options).items())))
    if key not in _COMPILED:
        log("compiling the kernel (numba)")
        block, specs, template, step = model(**build_options)
        ir, native = kernel_ir(block, step)
        guid = "{" + str(uuid.UUID(hashlib.md5(ir.encode() + block.tobytes()).hexdigest())) + "}"
        log("LLVM IR -> object (llvmlite)")
        _COMPILED[key] = dict(ir=ir, native=native, guid=guid, block=block, specs=specs,
                              template=template, options=dict(key[1]),
                              obj=_object_bytes(ir, native, "wrdyn_step"))
    return _COMPILED[key]


def _object_bytes(ir, native, symbol):
    with tempfile.TemporaryDirectory() as tmp:
        compile_object(ir, native, Path(tmp) / "kernel.o", symbol=symbol)
        return (Path(tmp) / "kernel.o").read_bytes()


def build(out_dir, progress=None, sanitize=False, **build_options):
    """Build DIR/wrdyn_contact.fmu for the wheelset build options; returns its path and a dict
    of facts (symbols stubbed, binary size, win64 built or why not). sanitize: link the
    wrapper with AddressSanitizer and UBSan (:data:`SANITIZE`; for a C test harness only: a
    host without the sanitizer runtime cannot load it; no win64)."""
    from . import wheelset_from
    step_log = progress or (lambda msg: None)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ws = wheelset_from(build_options)
    k = _contact_kernel(build_options, step_log)
    ir, native, guid, block = k["ir"], k["native"], k["guid"], k["block"]
    from ..contact.layout import rolling_radius
    facts = {"guid": guid, "memory_block_bytes": int(block.nbytes), "sanitize": bool(sanitize),
             "nominal_radius": float(ws.nominal_radius),
             "rolling_radius_centred": float(rolling_radius(ws))}   # for the rolling_radius parameter
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "kernel.o").write_bytes(k["obj"])
        stubs, funcs, datas = stubs_source(ir)
        facts["stubbed_functions"], facts["stubbed_data"] = funcs, datas
        (tmp / "stubs.c").write_text(stubs)
        (tmp / "wrdyn_config.h").write_text(config_header(
            guid, int(block.shape[0]), freeze_offset(k["specs"], k["template"])))
        fmu_root, so = _tree(tmp, MODEL_ID)
        step_log("linking the FMI 2.0 wrapper (gcc)")
        _link([SOURCES / "wrdyn_fmu.c"], tmp, so, sanitize)
        facts["win64"] = "skipped: sanitizer build" if sanitize else _win64(
            ir, native, tmp, fmu_root, guid, block)
        image = fmu_root / "resources" / "wrdyn_image.bin"
        facts["image_segments"] = len(write_image(block, image, guid))
        write_layout(fmu_root / "resources" / LAYOUT_FILE, guid, k)
        for f in ("wrdyn_fmu.c", "numba_support.c") + HEADERS:
            shutil.copy(SOURCES / f, fmu_root / "sources" / f)
        info = (f"{ws.wheel.name} on {ws.rail.name}, gauge {ws.gauge} m, back-to-back "
                f"{ws.back_to_back} m, r0 {ws.nominal_radius} m, inclination "
                f"{ws.rail_inclination:.5f}")
        (fmu_root / "modelDescription.xml").write_text(model_description(guid, info))
        facts["binary_bytes"] = so.stat().st_size
        path = _zip(fmu_root, out_dir / f"{MODEL_ID}.fmu")
        shutil.copy(so, out_dir / so.name)
    return path, facts


def _tree(tmp, model_id):
    """The FMU's folder tree under tmp; returns (root, path of the linux64 binary)."""
    root = tmp / "fmu"
    for d in ("binaries/linux64", "resources", "sources"):
        (root / d).mkdir(parents=True)
    return root, root / "binaries" / "linux64" / f"{model_id}.so"


def _zip(root, path):
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted(root.rglob("*")):
            if f.is_file():
                z.write(f, f.relative_to(root).as_posix())
    return path


def _link(sources, tmp, so, sanitize=False):
    """gcc: the wrapper, numba's support and stubs, the kernel object -> so (fmi2* only);
    sanitize: with :data:`SANITIZE`."""
    (tmp / "exports.map").write_text("{ global: fmi2*; local: *; };\n")
    flags = SANITIZE if sanitize else ["-O2"]
    run(["gcc", "-shared", "-fPIC", *flags, "-fvisibility=hidden", f"-I{fmi_headers()}",
         f"-I{tmp}", *map(str, sources), str(SOURCES / "numba_support.c"), str(tmp / "stubs.c"),
         str(tmp / "kernel.o"), "-o", str(so), f"-Wl,--version-script={tmp / 'exports.map'}",
         "-Wl,--no-undefined", "-lm"])


def _dynamics_kernel(model, speed, build_options, log):
    """The dynamics' right-hand side compiled once per process, model, speed and build
    options: {ir, native, guid, block, states, outs, nx, nrec, obj}."""
    from . import wheelset_from
    from ..dynamics.contact import PER_WHEELSET
    from .dynamics_me import block_rhs_function, kernel_ir as me_ir, me_layout, me_model
    from . import resolved_options
    key = ("dynamics", model, float(speed),
           tuple(sorted(resolved_options(build_options).items())))
    if key not in _COMPILED:
        m = me_model(model, wheelset_from(build_options))
        log("compiling the equations (numba)")
        block, specs, template, states, outs, nw = me_layout(m, speed)
        nx, nrec = len(states), nw * PER_WHEELSET
        ir, native = me_ir(nx, nrec, int(block.shape[0]), block_rhs_function(specs, template))
        guid = "{" + str(uuid.UUID(hashlib.md5(ir.encode() + block.tobytes()).hexdigest())) + "}"
        log("LLVM IR -> object (llvmlite)")
        _COMPILED[key] = dict(ir=ir, native=native, guid=guid, block=block, states=states,
                              outs=outs, nx=nx, nrec=nrec,
                              obj=_object_bytes(ir, native, "wrdyn_deriv"))
    return _COMPILED[key]


def build_dynamics(out_dir, model="wheelset", progress=None, speed=30.0, sanitize=False,
                   **build_options):
    """Build DIR/wrdyn_dynamics.fmu: the wheelset or bogie dynamics as a Model Exchange FMU
    (wrdyn.fmu.dynamics_me) on the build options' wheelset; returns its path and facts.
    sanitize: as for :func:`build` (also leaves the binary in DIR)."""
    from . import wheelset_from
    from .dynamics_me import ME_ID
    log = progress or (lambda msg: None)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ws = wheelset_from(build_options)
    k = _dynamics_kernel(model, speed, build_options, log)
    ir, guid, block, states, outs = k["ir"], k["guid"], k["block"], k["states"], k["outs"]
    nx, nrec = k["nx"], k["nrec"]
    facts = {"guid": guid, "memory_block_bytes": int(block.nbytes), "states": states,
             "outputs": [o[0] for o in outs], "model": model, "sanitize": bool(sanitize)}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "kernel.o").write_bytes(k["obj"])
        stubs, funcs, datas = stubs_source(ir)
        (tmp / "stubs.c").write_text(stubs)
        (tmp / "wrdyn_me_config.h").write_text("\n".join([
            "/* generated by wrdyn.fmu.build */", f"#define NX {nx}", f"#define NREC {nrec}",
            f"#define NOUT {len(outs)}", f"#define NMEM {int(block.shape[0])}",
            f'#define WRDYN_GUID "{guid}"', f"#define SPEED_START {float(speed)!r}",
            "#define SPEED_LO 0.1", "#define SPEED_HI 200.0",
            _c_array("X_START", "double", ["0.0"] * nx),
            _c_array("X_NOMINAL", "double", ["1.0"] * nx),
            _c_array("OUT_IDX", "int", [str(o[2]) for o in outs]), ""]))
        root, so = _tree(tmp, ME_ID)
        log("linking the FMI 2.0 Model Exchange wrapper (gcc)")
        _link([SOURCES / "wrdyn_me.c"], tmp, so, sanitize)
        image = root / "resources" / "wrdyn_image.bin"
        facts["image_segments"] = len(write_image(block, image, guid))
        for f in ("wrdyn_me.c", "numba_support.c") + HEADERS:
            shutil.copy(SOURCES / f, root / "sources" / f)
        info = (f"{model} dynamics (Hertz + FASTSIM, geometry table) on {ws.wheel.name} / "
                f"{ws.rail.name}; input speed [m/s]")
        (root / "modelDescription.xml").write_text(me_description(guid, info, states, outs, speed))
        facts["binary_bytes"] = so.stat().st_size
        path = _zip(root, out_dir / f"{ME_ID}.fmu")
        if sanitize:
            shutil.copy(so, out_dir / so.name)
    return path, facts


def _state_unit(name):
    base = name.rsplit(".", 1)[-1]
    rate = base.startswith("v")
    base = base[1:] if rate else base
    unit = "m" if base in ("y", "z", "s") else "rad"
    return unit + ("/s" if rate else "")


def _rate_unit(unit):
    """The unit of a state's derivative: m -> m/s, m/s -> m/s2."""
    return unit.replace("/s", "/s2") if "/s" in unit else unit + "/s"


def me_description(guid, info, states, outs, speed):
    """modelDescription.xml of the dynamics' ME FMU (value references as in wrdyn_me.c)."""
    from .dynamics_me import ME_ID
    nx = len(states)
    v = [real("speed", 0, "input", "continuous", "m/s", "running speed [m/s] (0.1-200)",
              float(speed))]
    v += [real(n, k + 1, "local", "continuous", _state_unit(n), "state", 0.0, initial="exact")
          for k, n in enumerate(states)]
    v += [real(f"der({n})", nx + 1 + k, "local", "continuous", _rate_unit(_state_unit(n)),
               f"time derivative of {n}", derivative=k + 2) for k, n in enumerate(states)]
    v += [real(n, 2 * nx + 1 + k, "output", "continuous", u, "wheel-rail contact record")
          for k, (n, u, _) in enumerate(outs)]
    units = sorted({_state_unit(n) for n in states} | {u for _, u, _ in outs if u != "1"} | {"m/s"}
                   | {_rate_unit(_state_unit(n)) for n in states})
    out_idx = [2 + 2 * nx + k for k in range(len(outs))]
    der_idx = [2 + nx + k for k in range(nx)]
    unk = lambda idx: "\n".join(f'      <Unknown index="{i}"/>' for i in idx)   # noqa: E731
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{ME_ID}" guid="{guid}"
  description="{escape('wrdyn ' + info)}" generationTool="wrdyn" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="{ME_ID}" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
{chr(10).join(f'    <Unit name="{u}"/>' for u in units)}
  </UnitDefinitions>
{log_categories_xml()}
  <DefaultExperiment startTime="0" stopTime="1"/>
  <ModelVariables>
{chr(10).join(v)}
  </ModelVariables>
  <ModelStructure>
    <Outputs>
{unk(out_idx)}
    </Outputs>
    <Derivatives>
{unk(der_idx)}
    </Derivatives>
    <InitialUnknowns>
{unk(out_idx + der_idx)}
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def _win64(ir, native, tmp, fmu_root, guid, block):
    cc = shutil.which("x86_64-w64-mingw32-gcc")
    if not cc:
        return "skipped: x86_64-w64-mingw32-gcc (Debian gcc-mingw-w64-x86-64) not installed"
    win_ir = re.sub(r'^target datalayout = ".*"$', "", ir, flags=re.M)
    compile_object(win_ir, native, tmp / "kernel_win.o", triple="x86_64-pc-windows-gnu")
    d = fmu_root / "binaries" / "win64"
    d.mkdir(parents=True)
    run([cc, "-shared", "-O2", f"-I{fmi_headers()}", f"-I{tmp}", str(SOURCES / "wrdyn_fmu.c"),
         str(SOURCES / "numba_support.c"), str(tmp / "stubs.c"), str(tmp / "kernel_win.o"),
         "-o", str(d / f"{MODEL_ID}.dll"), "-lm"])
    return "built"
