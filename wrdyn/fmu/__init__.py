"""The contact kernel as an FMI 2.0 FMU (Co-Simulation and Model Exchange), and its twin.

``wrdyn fmu build --out DIR`` writes ``DIR/wrdyn_contact.fmu`` (:func:`build`); the binary
holds the compiled kernel and needs no Python. :func:`evaluate` runs the same compiled code
in-process under the FMU's variable names.
"""
from functools import lru_cache

import numpy as np

from ..errors import WrdynError, check_int, check_range
from ..kernels.status import STATUS_TEXT
from . import variables as V

#: build options and their defaults: a pair (wrdyn.geometry.pairs; default s1002-uic60)
#: and any of its values overriding it (wheel, rail: names or profile files; gauge,
#: back_to_back, radius, gauge_height [m]; inclination [-], tan of the cant)
BUILD_DEFAULTS = dict(pair="s1002-uic60")
PAIR_OPTIONS = {"wheel": "wheel", "rail": "rail", "gauge": "gauge", "back_to_back": "back_to_back",
                "radius": "nominal_radius", "inclination": "rail_inclination",
                "gauge_height": "gauge_height"}


def resolved_options(options):
    """The build options as the seven wheelset values (wheel, rail, gauge, back_to_back,
    radius, inclination, gauge_height): the pair's, overridden by those given."""
    from ..geometry.pairs import pair
    valid = ["pair"] + list(PAIR_OPTIONS)
    unknown = set(options) - set(valid)
    if unknown:
        raise WrdynError(f"unknown build option(s) {sorted(unknown)}; known: {valid}")
    kw = pair(options.get("pair", BUILD_DEFAULTS["pair"]))
    out = {opt: kw[arg] for opt, arg in PAIR_OPTIONS.items()}
    out.update({k: v for k, v in options.items() if k != "pair" and v is not None})
    return out


def wheelset_from(options):
    from ..geometry import Wheelset
    o = resolved_options(options)
    return Wheelset(o["wheel"], o["rail"], gauge=o["gauge"], back_to_back=o["back_to_back"],
                    nominal_radius=o["radius"], rail_inclination=o["inclination"],
                    gauge_height=o["gauge_height"])


@lru_cache(maxsize=4)
def _model(key):
    from .layout import data, fmu_workspace, image, table_data
    ws = wheelset_from(dict(key))
    block, specs, template = image((data(ws), fmu_workspace(), table_data(ws)))
    return block, specs, template, _step(specs, template)


def _step(specs, template):
    """block_step for a layout, compiled once per process and layout: build options and FMU
    files with the same layout (profiles of as many breakpoints) share it."""
    import json
    skey = json.dumps([[[int(o), d, [int(n) for n in sh]] for o, d, sh in specs],
                       _lists(template)])
    if skey not in _STEPS:
        from .layout import block_step_function
        _STEPS[skey] = block_step_function(specs, template)
    return _STEPS[skey]


def _lists(t):
    return [_lists(x) for x in t] if isinstance(t, (tuple, list)) else int(t)


def model(**build_options):
    """(image block, layout specs, template, block_step) for the build options (cached)."""
    return _model(tuple(sorted(resolved_options(build_options).items())))


def default_vectors():
    inp = np.array([v[3] for v in V.INPUTS])
    par = np.array([v[3] for v in V.REAL_PARAMETERS] + [float(v[2]) for v in V.INTEGER_PARAMETERS])
    return inp, par


_FMU_MODELS = {}
_STEPS = {}


def _template(t):
    return tuple(_template(x) for x in t) if isinstance(t, list) else int(t)


def fmu_model(path):
    """(image block, block_step, build options, offset of the freeze mode in the block) of a
    built contact FMU, read from its resources (wrdyn_image.bin, wrdyn_layout.json): the data
    the FMU's binary runs on, whatever it was built with. Cached per file (path, size,
    mtime)."""
    import json
    import zipfile
    from pathlib import Path
    from .build import IMAGE_MAGIC, LAYOUT_FILE, fnv1a, read_image
    p = Path(path)
    if not p.is_file():
        raise WrdynError(f"fmu must be a built contact FMU file, got {str(path)!r} (no such file)")
    key = (str(p.resolve()), p.stat().st_size, p.stat().st_mtime_ns)
    if key in _FMU_MODELS:
        return _FMU_MODELS[key]
    try:
        with zipfile.ZipFile(p) as z:
            names = set(z.namelist())
            if f"resources/{LAYOUT_FILE}" not in names or "resources/wrdyn_image.bin" not in names:
                raise WrdynError(f"fmu {str(path)!r} has no resources/{LAYOUT_FILE} and "
                                 "resources/wrdyn_image.bin: not a contact FMU of this wrdyn "
                                 "(`wrdyn fmu build` writes them; rebuild it)")
            rec = json.loads(z.read(f"resources/{LAYOUT_FILE}"))
            raw = z.read("resources/wrdyn_image.bin")
            md = z.read("modelDescription.xml").decode()
    except zipfile.BadZipFile:
        raise WrdynError(f"fmu {str(path)!r} is not an FMU (zip) file") from None
    mine = {"inputs": [v[0] for v in V.INPUTS],
            "parameters": [v[0] for v in V.REAL_PARAMETERS + V.INTEGER_PARAMETERS],
            "outputs": [v[0] for v in V.OUTPUTS] + [v[0] for v in V.INTEGER_OUTPUTS]}
    for k, names_ in mine.items():
        if rec.get(k) != names_:
            raise WrdynError(f"fmu {str(path)!r} was built with other {k} than this wrdyn's "
                             "(another version): rebuild it with `wrdyn fmu build`")
    guid = rec["guid"]
    if f'guid="{guid}"' not in md or raw[:8] != IMAGE_MAGIC:
        raise WrdynError(f"fmu {str(path)!r}: its image or layout does not belong to its "
                         "modelDescription.xml (GUID)")
    import tempfile
    with tempfile.NamedTemporaryFile(suffix=".bin") as tmp:
        tmp.write(raw)
        tmp.flush()
        block, ghash = read_image(tmp.name)
    if ghash != fnv1a(guid):
        raise WrdynError(f"fmu {str(path)!r}: its image was written for another GUID")
    specs = [(int(o), d, tuple(sh)) for o, d, sh in rec["specs"]]
    template = _template(rec["template"])
    _FMU_MODELS[key] = (block, _step(specs, template), dict(rec["build_options"]),
                        _freeze_at(specs, template))
    return _FMU_MODELS[key]


def _freeze_at(specs, template):
    from .layout import freeze_offset
    return freeze_offset(specs, template)


def evaluate(inputs=None, parameters=None, jacobian=False, fmu=None, jacobian_step=1.0,
             **build_options):
    """Run the FMU's kernel in-process: inputs and parameters by FMU name (defaults as in the
    model description); returns every output by name (SI; Integer outputs as int) and
    ``status_text``.

    The wheelset: ``fmu="build/wrdyn_contact.fmu"`` runs on a built FMU's own resources
    (profiles, geometry table, constants: whatever it was built with; :func:`fmu_model`);
    otherwise the build options of ``wrdyn fmu build`` (:data:`BUILD_DEFAULTS`): ``pair``
    (a name of wrdyn.geometry.pairs or a TOML file; default s1002-uic60) and any of
    ``wheel, rail, gauge, back_to_back, radius, inclination, gauge_height`` (SI) overriding
    the pair's values, e.g. ``evaluate(..., pair="s1002cn-cn60")``. A value that is not a finite number within its range
    (:data:`variables.LIMITS`) raises WrdynError naming it: where the FMU answers fmi2Error.
    The kernel's own status 3 remains for combinations (loads of 0 in normal_mode 0), and
    status 6 "grid too large" says that a fixed ``dx`` is too fine for the FMU's 64 x 64 KP /
    exact grid (the FMU answers fmi2Error with that message).

    jacobian: also ``res["jacobian"][output][input]``, the derivative of every Real output by
    ws.y, ws.yaw, ws.vy, ws.vyaw, load.left and load.right (SI), by the central differences of
    the FMU's fmi2GetDirectionalDerivative (steps :data:`variables.FD_STEP`; the perturbed
    evaluations reuse the grids, switch choices and load paths of the base one, so KP's and
    the exact solver's derivatives do not see their grids resized between the two);
    jacobian_step: the steps are FD_STEP times this factor (1: the FMU's)."""
    inp, par = default_vectors()
    names_in = [v[0] for v in V.INPUTS]
    names_par = [v[0] for v in V.REAL_PARAMETERS] + [v[0] for v in V.INTEGER_PARAMETERS]
    for src, names, vec, what in ((inputs, names_in, inp, "input"),
                                  (parameters, names_par, par, "parameter")):
        if src is not None and not isinstance(src, dict):
            raise WrdynError(f"{what}s must be a dict of name: value, got {type(src).__name__}")
        for k, val in (src or {}).items():
            if not isinstance(k, str) or k not in names:
                raise WrdynError(f"unknown {what} {k!r}; known: {', '.join(names)}")
            lo, hi = V.LIMITS[k]
            if isinstance(lo, int):
                vec[names.index(k)] = check_int(f"{what} {k}", val, lo, hi)
            else:
                vec[names.index(k)] = check_range(f"{what} {k}", val, lo, hi)
            if k == "rolling_radius" and 0.0 < vec[names.index(k)] < V.ROLLING_RADIUS_MIN:
                raise WrdynError(f"parameter rolling_radius must be 0 (the centred wheelset's) "
                                 f"or within [{V.ROLLING_RADIUS_MIN:g}, {hi:g}] m, got {val!r}")
    if fmu is not None:
        if build_options:
            raise WrdynError("give fmu= or build options, not both: the FMU's resources hold its "
                             f"build options; got {sorted(build_options)}")
        block, step, _, fz_at = fmu_model(fmu)
    else:
        block, specs, template, step = model(**build_options)
        fz_at = _freeze_at(specs, template)
    mem = block.copy()
    out = np.zeros(V.N_OUT)
    st = step(inp, par, out, mem)
    res = {name: float(out[i]) for i, (name, _, _) in enumerate(V.OUTPUTS)}
    n = len(V.OUTPUTS)
    for j, (name, _) in enumerate(V.INTEGER_OUTPUTS):
        res[name] = int(out[n + j])
    res["status_text"] = STATUS_TEXT.get(int(st), str(st))
    if jacobian:
        f = check_range("jacobian_step", jacobian_step, 1e-3, 1e3)
        res["jacobian"] = _jacobian(step, inp, par, mem, names_in, fz_at, f)
    return res


def _jacobian(step, inp, par, mem, names_in, fz_at, factor=1.0):
    """{output: {input: d output / d input}} by central differences (as the FMU's): the
    perturbed evaluations run on the grids, switch choices and load paths the base
    evaluation recorded (freeze mode at mem[fz_at]: wrdyn.contact.point_kernels, "Frozen
    grids")."""
    from .layout import FZ_FROZEN, FZ_RECORD
    jac = {name: {} for name, _, _ in V.OUTPUTS}
    out_p, out_m = np.zeros(V.N_OUT), np.zeros(V.N_OUT)
    mem[fz_at] = FZ_FROZEN
    try:
        for name in V.JACOBIAN_INPUTS:
            k = names_in.index(name)
            h = V.FD_STEP[name] * factor
            x = inp[k]
            inp[k] = x + h
            s1 = step(inp, par, out_p, mem)
            inp[k] = x - h
            s2 = step(inp, par, out_m, mem)
            inp[k] = x
            if s1 in (3, 6) or s2 in (3, 6):
                raise WrdynError(f"the Jacobian's perturbed {name} (+-{h:g}) leaves the valid "
                                 "range")
            for i, (out_name, _, _) in enumerate(V.OUTPUTS):
                jac[out_name][name] = float((out_p[i] - out_m[i]) / (2.0 * h))
    finally:
        mem[fz_at] = FZ_RECORD
    return jac
