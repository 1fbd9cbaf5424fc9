"""The seed paper's study (An et al. 2019) rerun with wrdyn: ``wrdyn paper --out DIR``."""
from .run import compute, paper, summary

__all__ = ["paper", "compute", "summary"]
