"""``wrdyn fmu build``: the contact kernel as an FMI 2.0 FMU."""
import sys


def add_parser(sub, wheelset_args):
    f = sub.add_parser("fmu", help="the contact kernel as an FMI 2.0 FMU (CS + ME)",
                       description="Build an FMI 2.0 FMU (Co-Simulation and Model Exchange, no "
                                   "continuous states) whose binary holds the compiled contact "
                                   "kernel and needs no Python. Profiles and wheelset geometry are "
                                   "baked in at build time; variables are SI (see the model "
                                   "description).")
    fs = f.add_subparsers(dest="fmu_command", required=True)
    b = fs.add_parser("build", help="build DIR/wrdyn_contact.fmu")
    b.add_argument("--out", required=True, help="output directory")
    wheelset_args(b)
    b.set_defaults(func=cmd_build)
    return f


def cmd_build(a):
    from tqdm import tqdm
    from .fmu.build import build
    opts = dict(wheel=a.wheel, rail=a.rail, gauge=a.gauge, back_to_back=a.back_to_back,
                radius=a.radius, inclination=a.inclination, gauge_height=a.gauge_height)
    bar = tqdm(total=3, desc="fmu build", file=sys.stderr)

    def progress(msg):
        if bar.n or bar.postfix:
            bar.update(1)
        bar.set_postfix_str(msg)
    path, facts = build(a.out, progress=progress, **opts)
    bar.update(1)
    bar.close()
    print(f"{path}  ({facts['binary_bytes'] / 1e3:.0f} kB binary, GUID {facts['guid']})")
    print(f"win64: {facts['win64']}")
    return 0
