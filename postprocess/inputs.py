"""What every post-processing script does with a file it cannot use: one line on stderr naming
the file and what is missing, and exit status 2 -- never a traceback.

    require_h5(path, "forces file", datasets=("t_over_T", "CL"))
    sys.exit(run(main))   # OSError, KeyError, ValueError from main -> one line, exit 2
"""

import argparse
import os
import sys

import h5py


class InputError(Exception):
    """A file that is missing, not HDF5, or not the winglbm file asked for."""


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """--help that shows every default and keeps the description's line breaks; an option
    without a value by default says in its own help what happens then."""

    def _get_help_string(self, action):
        if action.default in (None, False) or "default" in (action.help or ""):
            return action.help
        return super()._get_help_string(action)


def require_h5(path, kind, datasets=(), groups=(), any_of=()):
    """Raises InputError unless `path` is an HDF5 file holding every dataset of `datasets`, every
    group of `groups` and at least one of `any_of` (names or paths)."""
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file (expected a winglbm {kind})")
    if os.path.isdir(path):
        raise InputError(f"{path}: is a folder, not a winglbm {kind}")
    if not h5py.is_hdf5(path):
        raise InputError(f"{path}: not an HDF5 file (expected a winglbm {kind})")
    with h5py.File(path, "r") as f:
        missing = [n for n in (*datasets, *groups) if n not in f]
        if any_of and not any(n in f for n in any_of):
            missing.append(" or ".join(any_of))
    if missing:
        raise InputError(f"{path}: not a winglbm {kind}: no " + ", ".join(missing))


def require_dir(path, kind):
    if not os.path.isdir(path):
        raise InputError(f"{path}: no such folder (expected {kind})")


def run(main, argv=None):
    """Calls main(argv); a bad input becomes one line on stderr and exit status 2."""
    prog = os.path.basename(sys.argv[0])
    try:
        return main(argv)
    except InputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
    except (OSError, KeyError, ValueError) as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
    return 2
