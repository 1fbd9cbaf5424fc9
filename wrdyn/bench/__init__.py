"""Switching-strategy benchmarks on Dask distributed, with a resumable store
(``wrdyn bench switch``); the same engine runs ``wrdyn paper`` and the switch calibration."""
from .engine import Engine, run_all
from .store import Store
from .strategies import BUILTIN, Strategy, load_toml
from .switch import bench_switch

__all__ = ["Engine", "run_all", "Store", "Strategy", "BUILTIN", "load_toml", "bench_switch"]
