"""The ``bogie`` command line: ``main(argv) -> int``, testable without a shell.

Each subcommand lives in ``simulator/cli/<module>.py`` with ``register`` (its
arguments) and ``run`` (its work); what they share is in
:mod:`simulator.cli.common`. Heavy imports (scipy, numba, h5py, matplotlib)
happen inside ``run`` so that ``bogie --help`` stays fast.

Exit status: 0 success, 1 a failed validation, 2 bad input.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys

from simulator import __version__
from simulator.errors import InputError, WriteError

#: Subcommand -> module under simulator.cli. Order is the help order.
COMMANDS = {
    "critical-speed": "stability",
    "modes": "stability",
    "parameters": "parameters",
    "vehicles": "vehicles",
    "predict": "predict",
    "track": "track",
    "simulate": "simulate",
    "validate": "validate",
    "export": "export",
    "sweep": "sweep",
    "bifurcation": "bifurcation",
    "assess": "assess",
    "comfort": "comfort",
    "contact-geometry": "contact_geometry",
    "figures": "figures",
    "scenarios": "scenarios",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, with a suggestion for a misspelt command
        import re

        m = re.search(r"invalid choice: '([^']*)'", message)
        if m and "COMMAND" in message:
            from simulator.scenario import did_you_mean

            message = f"unknown command {m.group(1)!r}{did_you_mean(m.group(1), COMMANDS)}; commands: " \
                      f"{', '.join(COMMANDS)}"
        # main() prints "bogie: error: ": a subcommand names itself, the top level adds nothing (it said
        # "bogie: error: bogie: ..." twice, issue 28)
        where = self.prog.removeprefix("bogie").strip()
        raise InputError(f"{where}: {message}" if where else message)


EXAMPLES = {
    "critical-speed": "bogie critical-speed --set k_x=20e6",
    "modes": "bogie modes --speed 200 --shapes",
    "parameters": "bogie parameters y32-high-irregularity --set k_x=20e6   (or: --set vehicle.model=coach-y32)",
    "vehicles": "bogie vehicles; bogie vehicles coach-y32 --json",
    "predict": "bogie predict --speed 200 --json",
    "track": "bogie track --level high --length 2000 --dx 0.05 --seed 3 --out track.csv --plot track.png",
    "simulate": "bogie simulate --speed 200 --realisations 50 --duration 60 --out run.h5",
    "validate": "bogie validate run.h5 --report validation/   (or: bogie validate --speeds 50:250:25)",
    "export": "bogie export run.h5 --channels rear,eta_rear --realisations 0:10 --time 10:20 --decimate 5 --out rear.csv",
    "sweep": "bogie sweep scenarios/y32-kx-sweep-200kmh.toml --monte-carlo --realisations 32 --out kx.h5",
    "bifurcation": "bogie bifurcation --nonlinear --speeds 150:300:10 --out bif.h5 --plot bif.png",
    "assess": "bogie assess --speeds 100:250:10 --level high --out assess.h5 --plot assess.png",
    "comfort": "bogie comfort coach-y32-200kmh --speeds 160:250:45 --duration 300 --json --plot comfort.png",
    "contact-geometry": "bogie contact-geometry --json --plot cg.png   (or: --wheel my.prw --rail my.csv --gauge-mm 1437)",
    "figures": "bogie figures --out figures/ --format pdf --monte-carlo",
    "scenarios": "bogie scenarios; bogie simulate smoke; bogie scenarios measured-track-example --out mine/",
}


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="bogie",
        description="Hunting of a railway bogie on track with random alignment irregularities "
                    "(linear 6-DOF model; speeds on the command line in km/h, everything else SI).",
        epilog="Examples:\n" + "\n".join(f"  {v}" for v in EXAMPLES.values()),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"bogie-hunting {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, module in COMMANDS.items():
        mod = importlib.import_module(f"simulator.cli.{module}")
        p = mod.register(sub, name)
        p.epilog = f"Example:\n  {EXAMPLES.get(name, '')}"
        p.formatter_class = argparse.RawDescriptionHelpFormatter
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    0 success, 1 a failed validation, 2 bad input or an output that cannot be
    written, 130 / 143 stopped by SIGINT / SIGTERM. A closed standard output
    (``bogie modes | head -1``) is a normal end of output: status 0.
    """
    from simulator import interrupts

    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    logging.basicConfig(level=logging.DEBUG if debug else logging.WARNING, format="bogie: %(message)s")
    interrupts.install()  # before any file exists
    old_hook = sys.unraisablehook
    if not debug:  # h5py reports failed closes of a broken file from destructors: one line is enough
        sys.unraisablehook = lambda u: logging.debug("ignored in %r: %s", u.object, u.exc_value)
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        if sys.stdout is None:  # started with stdout closed (`bogie simulate >&-`): print() would drop it
            raise InputError("standard output is closed: the results are printed there; give it a file or "
                             "/dev/null")
        threads = os.environ.get("NUMBA_NUM_THREADS")
        if threads is not None and not (threads.strip().isdigit() and int(threads) >= 1):
            # numba reads it on import and raises ValueError there (a traceback, exit 1: issue 28)
            raise InputError(f"NUMBA_NUM_THREADS={threads!r} must be an integer >= 1 (the threads numba may use), "
                             "or unset")
        for opt in ("out", "report", "plot"):  # an empty name was taken for "not given" (issue 28)
            if getattr(args, opt, None) == "":
                raise InputError(f"--{opt} '' is empty: give a file or directory name, or leave the option out")
        return int(args._run(args) or 0)
    except InputError as exc:
        if debug:
            raise
        if isinstance(exc, WriteError):
            # Nothing of the failed file may be freed now (HDF5 can crash closing it): the exception
            # keeps its objects alive, the collector stops, and console_main ends the process.
            import gc

            _STATE["hard_exit"] = True
            if _STATE["console"]:
                _STATE["keep"] = exc
                gc.disable()
        _print_error(str(exc))
        return 2
    except MemoryError:
        if debug:
            raise
        _print_error("out of memory (the resource estimate did not foresee it); reduce the run")
        return 2
    except ValueError as exc:  # numba's, on the first parallel kernel: a layer that does not load
        if debug or "threading layer" not in str(exc):
            raise
        layer = os.environ.get("NUMBA_THREADING_LAYER", "")
        _print_error(f"NUMBA_THREADING_LAYER={layer!r}: numba could not load that threading layer (install "
                     "it, or unset the variable so that numba takes one that loads)")
        return 2
    except BrokenPipeError:
        _silence_stdout()
        return 0
    except OSError as exc:  # a write no writer caught (ENOSPC, EIO, EACCES): one line
        if debug:
            raise
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        _print_error(f"cannot write: {where}{exc.strerror or exc}")
        return 2
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0)
    except KeyboardInterrupt as exc:
        status = interrupts.exit_status()
        detail = f"; {exc.args[0]}" if exc.args and isinstance(exc.args[0], str) else ""
        _print_error(("interrupted" if status == 130 else "terminated (SIGTERM)") + detail, prefix="bogie: ")
        return status
    finally:
        sys.unraisablehook = old_hook
        interrupts.uninstall()


#: Set when an output's writes failed: the console entry point then skips HDF5's shutdown.
_STATE = {"hard_exit": False, "console": False}


def _print_error(message: str, prefix: str = "bogie: error: ") -> None:
    try:
        print(prefix + " ".join(message.split()), file=sys.stderr)
    except (BrokenPipeError, OSError):
        pass


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not fail again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def console_main() -> int:
    """The ``bogie`` executable: :func:`main`, then exit; after a failed write without HDF5's shutdown
    (which can crash on such a file), the lock and descriptors being released by the exit itself."""
    import os

    _STATE["hard_exit"], _STATE["console"] = False, True
    code = main()
    if _STATE["hard_exit"]:  # the garbage collector stays off until the process ends
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError, AttributeError):  # (None: a stream closed at the start)
                pass
        os._exit(code)
    try:
        if sys.stdout is not None:
            sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
    return code
