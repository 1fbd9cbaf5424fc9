"""The one exception type of wrdyn: bad input, named by argument and value."""


class WrdynError(ValueError):
    """Raised for bad input; the message names the argument (or file and line) and the value."""


def check_finite(name, value):
    """Return ``float(value)``; raise :class:`WrdynError` naming ``name`` if it is not a finite number."""
    if isinstance(value, (str, bytes)) or getattr(value, "ndim", 0) != 0:
        raise WrdynError(f"{name} must be a number, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise WrdynError(f"{name} must be a number, got {value!r}") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise WrdynError(f"{name} must be finite, got {value!r}")
    return v


def check_positive(name, value):
    """Return ``float(value)``; raise :class:`WrdynError` unless it is finite and > 0."""
    v = check_finite(name, value)
    if v <= 0.0:
        raise WrdynError(f"{name} must be > 0, got {value!r}")
    return v


def check_range(name, value, lo, hi, unit="", lo_open=False):
    """Return ``float(value)``; raise :class:`WrdynError` unless it is finite and within
    [lo, hi] ((lo, hi] with ``lo_open``). The bounds are the physically meaningful range the
    argument is documented for (see docs/reliability.md), so that no overflow can turn a
    result into NaN or Inf."""
    v = check_finite(name, value)
    if v > hi or v < lo or (lo_open and v == lo):
        u = f" {unit}" if unit else ""
        left = "(" if lo_open else "["
        raise WrdynError(f"{name} must be in {left}{lo:g}, {hi:g}]{u}, got {value!r}")
    return v


def check_choice(name, value, choices):
    """Return ``value`` if it is one of ``choices`` (any type, unhashable ones included), else
    raise :class:`WrdynError` listing them."""
    ok = isinstance(value, str) or not all(isinstance(c, str) for c in choices)
    if ok:
        try:
            ok = bool(value in choices)
        except (TypeError, ValueError):
            ok = False
    if not ok:
        raise WrdynError(f"{name} must be one of {', '.join(map(str, choices))}, got {value!r}")
    return value


def check_int(name, value, lo, hi):
    """Return ``int(value)`` for an integral number within [lo, hi], else WrdynError."""
    v = check_finite(name, value)
    if v != int(v) or not lo <= v <= hi:
        raise WrdynError(f"{name} must be an integer in [{lo}, {hi}], got {value!r}")
    return int(v)
