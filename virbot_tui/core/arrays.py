"""The arrays the public API accepts: real numbers, finite and within range, or a ValueError that names the
argument, the offending value and where it is (row and column).

Without these checks numpy would drop the imaginary part of complex input, turn ``True`` into 1.0 and the
string ``"12"`` into 12.0, raise OverflowError on integers of 309 digits, or compute on with NaN and warn.
"""

from __future__ import annotations

import numbers

import numpy as np

# Every coordinate (mm) and angle (degrees) the arm's functions accept: a float this large still resolves
# 1e-7, and products of two such values stay far from float64's overflow.
LARGEST_MAGNITUDE = 1e9


def show(value: object) -> str:
    """``value`` for a message: numbers as Python prints them, huge integers cut to their first digits."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, numbers.Integral):
        value = int(value)
        if value.bit_length() <= 133:  # up to 40 digits
            return str(value)
        if value.bit_length() < 1024:
            return f"{float(value):.6g}"
        # str() of an integer this long is slow, and refused beyond 4300 digits
        return f"{'-' if value < 0 else ''}an integer of about {int(value.bit_length() * 0.30103) + 1} digits"
    text = repr(value)
    return text if len(text) <= 60 else text[:59] + "…"


def bound(largest: float) -> str:
    """A limit as people write it: 1e9, 100000, 0.5."""
    return f"{largest:.0e}".replace("e+0", "e").replace("e+", "e") if largest >= 1e6 else f"{largest:g}"


def position(index: tuple[int, ...]) -> str:
    """Where an element sits, in words: "at row 3, column 1" for tables, "at index 3" for vectors."""
    if len(index) == 1:
        return f"at index {index[0]}"
    if len(index) == 2:
        return f"at row {index[0]}, column {index[1]}"
    return f"at index {list(index)}"


def real_array(values: object, name: str) -> np.ndarray:
    """``values`` as a float64 array (no copy when it already is one), or ValueError if any is not a real number.

    Refused: complex numbers (even with a zero imaginary part: a complex array is rarely meant as real),
    booleans, strings, None and other objects, ragged nesting. Python integers too large for a float are
    refused here too; range and finiteness are :func:`check_range`'s. So are masked arrays, whose mask
    ``np.asarray`` drops: the arm would be computed at the values hidden under it.
    """
    if isinstance(values, np.ma.MaskedArray):
        masked = np.flatnonzero(np.ma.getmaskarray(values))
        first = f" (the first {position(np.unravel_index(int(masked[0]), values.shape))})" if len(masked) else ""
        raise ValueError(f"{name} must be a plain array, not a masked array: its masked values{first} would count")
    try:
        a = np.asarray(values)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be an array of numbers with rows of equal length, got {show(values)}") from None
    kind = a.dtype.kind
    if kind in "iuf" and isinstance(values, (list, tuple)) and kind != "b":
        # numpy reads True in [0.5, True] as 1.0: a list is looked through for booleans (lists are slow anyway)
        given = np.asarray(values, dtype=object)
        flags = np.frompyfunc(lambda item: isinstance(item, (bool, np.bool_)), 1, 1)(given)
        if np.any(flags):
            index = np.unravel_index(int(np.argmax(flags)), given.shape)
            raise ValueError(f"{name} must be numbers, got {given[index]!r} {position(index)}")
    if kind in "iuf":
        with np.errstate(over="ignore"):  # float128 beyond float64's range becomes inf, reported by check_range
            return a.astype(np.float64, copy=False)
    if kind == "c" and a.size:
        imaginary = np.flatnonzero(a.imag.ravel())
        first = int(imaginary[0]) if len(imaginary) else 0
        index = np.unravel_index(first, a.shape) if a.ndim else ()
        raise ValueError(f"{name} must be real numbers, got {show(a[index])} {position(index)}".rstrip())
    if kind == "c":
        return np.zeros(a.shape)
    # Anything else (booleans, strings, objects) is looked at element by element, as given: numpy would have
    # turned [0.0, "1"] into strings, hiding which element was the string.
    return _object_array(np.asarray(values, dtype=object) if kind != "O" else a, name)


def _object_array(a: np.ndarray, name: str) -> np.ndarray:
    """An object array whose every element is a real number, as float64, else ValueError at the first that
    is not (element by element: each element's type must be seen)."""
    out = np.empty(a.shape)
    for index, item in np.ndenumerate(a):
        where = position(index) if a.ndim else ""
        if isinstance(item, (bool, np.bool_)) or not isinstance(item, numbers.Real):
            what = "real numbers" if isinstance(item, numbers.Complex) and not isinstance(item, bool) else "numbers"
            raise ValueError(f"{name} must be {what}, got {show(item)} {where}".rstrip())
        try:
            out[index] = float(item)
        except OverflowError:
            raise ValueError(
                f"{name} must be numbers within ±{bound(LARGEST_MAGNITUDE)}, got {show(item)} {where}".rstrip()
            ) from None
    return out


def check_range(a: np.ndarray, name: str, largest: float | None = LARGEST_MAGNITUDE, unit: str = "") -> None:
    """ValueError unless every element of float64 ``a`` is finite and, when ``largest`` is given, within ±largest.

    Two reductions settle the usual case (NaN fails them too) without a temporary array.
    """
    if a.size == 0:
        return
    low, high = a.min(), a.max()
    if np.isfinite(low) and np.isfinite(high) and (largest is None or (low >= -largest and high <= largest)):
        return
    bad = ~np.isfinite(a) if largest is None else ~(np.abs(a) <= largest)
    index = np.unravel_index(int(np.argmax(bad)), a.shape) if a.ndim else ()
    value = a[index]
    where = f" {position(index)}" if a.ndim else ""
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}{where}")
    raise ValueError(f"{name} must be within ±{bound(largest)}{unit}, got {value:g}{where}")


def real_scalar(value: object, name: str, largest: float | None = None) -> float:
    """A real, finite number (bool refused) as float, within ±largest when given, or ValueError."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {show(value)}")
    try:
        number = float(value)
    except OverflowError:
        raise ValueError(f"{name} must be a finite number, got {show(value)}") from None
    if not np.isfinite(number):
        raise ValueError(f"{name} must be finite, got {number}")
    if largest is not None and abs(number) > largest:
        raise ValueError(f"{name} must be within ±{bound(largest)}, got {number:g}")
    return number
