"""The package's exceptions for bad input and for outputs that cannot be written."""


class InputError(ValueError):
    """Bad user input: a value out of range, an unknown name, a malformed file.

    The message is one line that names the offending value and what would be
    accepted. The command line prints it and exits with status 2.
    """


class DiskFullError(InputError):
    """A block would not fit on the disk: the run stopped before writing it (the partial is consistent)."""


class WriteError(InputError):
    """A write to an output file failed (ENOSPC, EIO): one line; ``--resume`` checks the partial.

    The command line exits with status 2 without running HDF5's shutdown, which can
    crash on a file whose writes failed.
    """
