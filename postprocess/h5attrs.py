"""Reading winglbm's HDF5 attributes: the solver writes numbers as float64 scalars or 1-D
arrays (origin, spacing) and strings as fixed-length C strings; these helpers return plain
Python floats, numpy vectors and str whatever h5py hands back."""

import numpy as np


def attr_float(attrs, name, default=None):
    """A numeric scalar attribute as float (a 1-element array counts as a scalar)."""
    if name not in attrs:
        if default is None:
            raise KeyError(f"attribute {name!r} missing")
        return float(default)
    return float(np.asarray(attrs[name]).reshape(-1)[0])


def attr_vector(attrs, name, length=None):
    """A numeric attribute as a float64 vector; a scalar is repeated to `length`."""
    value = np.asarray(attrs[name], dtype=np.float64).reshape(-1)
    if length is not None and value.size == 1:
        value = np.repeat(value, length)
    if length is not None and value.size != length:
        raise ValueError(f"attribute {name!r} has {value.size} values, expected {length}")
    return value


def attr_str(attrs, name, default=None):
    """A string attribute as str (bytes are decoded, trailing NULs dropped)."""
    if name not in attrs:
        return default
    value = attrs[name]
    if isinstance(value, np.ndarray):
        value = value.reshape(-1)[0]
    if isinstance(value, (bytes, np.bytes_)):
        value = value.decode("utf-8", "replace")
    return str(value).rstrip("\x00")
