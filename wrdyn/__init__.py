"""wrdyn: wheel-rail rolling contact for railway vehicle dynamics.

SI units at every public interface (m, N, Pa, rad, s; spin creepage 1/m).
"""
from .errors import WrdynError
from . import profiles
from .material import Material
from .geometry import Wheelset, ContactPoint, ContactGeometry
from . import contact, reference
from .contact import solve_contact, solve_contacts, solve_wheel

__all__ = ["WrdynError", "profiles", "contact", "reference", "Material", "Wheelset", "ContactPoint",
           "ContactGeometry", "solve_contact", "solve_contacts", "solve_wheel"]
__version__ = "0.1.0"
