"""Helpers every command shares: the common options, the scenario they name, output, progress, signals.

Commands (``simulator.cli.<command>``) import from here, never from each
other.
"""

from __future__ import annotations

import argparse
import contextlib
import json
from typing import Any

from simulator.errors import InputError


def common_options(parser: argparse.ArgumentParser, *, scenario: bool = True, speed: bool = True,
                   track: bool = True, out: bool = True) -> None:
    """Add the options every command shares, with the same names everywhere."""
    if scenario:
        parser.add_argument("scenario", nargs="?", default=None, metavar="SCENARIO",
                            help="scenario TOML file (default: the built-in Y32 at 200 km/h)")
        parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                            help="override a scenario key by dotted name (track.level=high); a bare "
                                 "parameter name means vehicle.NAME (k_x=10e6, SI units); repeatable")
    if speed:
        parser.add_argument("--speed", type=float, metavar="KMH", help="forward speed in km/h")
    if track:
        parser.add_argument("--psd", metavar="NAME",
                            help="track spectrum: ore-alignment, measured (track.file) or tabulated (track.psd_file)")
        parser.add_argument("--level", metavar="low|high", help="irregularity level")
        parser.add_argument("--convention", metavar="paper|one-sided",
                            help="PSD convention: 'paper' reads variance = (1/pi) int S dOmega (eq. 18), "
                                 "'one-sided' reads variance = int S dOmega")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    if out:
        parser.add_argument("--out", metavar="FILE", help="write results to FILE")
    parser.add_argument("--quiet", action="store_true", help="no progress output")
    parser.add_argument("--debug", action="store_true", help="show tracebacks")


def scenario_from_args(args: argparse.Namespace):
    """Load the scenario named on the command line and apply the shared overrides."""
    from simulator.scenario import apply_overrides, load_scenario

    s = load_scenario(getattr(args, "scenario", None))
    s = apply_overrides(s, getattr(args, "overrides", []) or [])
    direct: dict[str, Any] = {}
    if getattr(args, "speed", None) is not None:
        direct["speed_km_h"] = args.speed
    for opt, key in (("psd", "track.psd"), ("level", "track.level"), ("convention", "track.convention")):
        if getattr(args, opt, None) is not None:
            direct[key] = getattr(args, opt)
    return s.with_overrides(direct) if direct else s


def set_help(parser, option: str, text: str) -> None:
    """Replace the help text of ``option`` (a shared option whose meaning a command refines)."""
    for action in parser._actions:
        if option in action.option_strings:
            action.help = text
            return
    raise KeyError(option)


def emit(args: argparse.Namespace, payload: dict, table: str) -> None:
    """Print the JSON payload (``--json``) or the human-readable table."""
    import sys

    try:
        print(json.dumps(payload, indent=2, allow_nan=True) if args.json else table)
        sys.stdout.flush()
    except BrokenPipeError:
        raise  # a closed pipe (`| head`) is a normal end of output
    except OSError as exc:  # a full disk under a redirection: say where the write failed (issue 28)
        raise InputError(f"cannot write the results to standard output: {exc.strerror or exc}") from None


def simulation_options(p, *, outputs: bool = True, allow_unstable: bool = True) -> None:
    """Options shared by the commands that run ensembles (simulate, validate, sweep, assess); the
    integrator (``simulation.method``) is ``--method`` in every one."""
    p.add_argument("--realisations", type=int, metavar="N", help="ensemble size (simulation.realisations)")
    p.add_argument("--duration", type=float, metavar="SECONDS", help="recorded duration (simulation.duration_s)")
    p.add_argument("--seed", type=int, metavar="N", help="root seed (simulation.seed)")
    p.add_argument("--method", dest="integrator", metavar="rk4|exact", help="integrator (simulation.method)")
    p.add_argument("--dt", type=float, metavar="SECONDS", help="time step (default: automatic, 0.1 %% PSD error)")
    p.add_argument("--warm-up", type=float, metavar="SECONDS", help="discarded transient (default: from the eigenvalues)")
    p.add_argument("--threads", type=int, metavar="N", help="numba threads (default: all cores)")
    if allow_unstable:
        p.add_argument("--allow-unstable", action="store_true",
                       help="simulate above the critical speed: each realisation stops when a wheelset "
                            "leaves the flange clearance")
    p.add_argument("--nonlinear", action="store_true",
                   help="nonlinear wheel-rail contact: contact.flange_contact = true, and contact.creep_law = "
                        "vermeulen-johnson (saturation at mu Q) unless the scenario or --set chose another "
                        "saturating law (other values: --set contact.KEY=VALUE)")
    p.add_argument("--allow-large", action="store_true",
                   help="run even when the estimate exceeds the limits: 1e12 realisation-steps, the memory "
                        "available, the free disk space (simulation.allow_large)")
    if outputs:
        outputs_option(p)


def simulation_overrides(args) -> dict:
    out = {}
    for opt, key in (("realisations", "simulation.realisations"), ("duration", "simulation.duration_s"),
                     ("seed", "simulation.seed"), ("integrator", "simulation.method"), ("dt", "simulation.dt_s"),
                     ("warm_up", "simulation.warm_up_s"), ("outputs", "simulation.outputs")):
        value = getattr(args, opt, None)
        if value is not None:
            out[key] = value
    if getattr(args, "allow_large", False):
        out["simulation.allow_large"] = True
    return out


def nonlinear_overrides(s) -> dict:
    """What ``--nonlinear`` changes in scenario ``s``: the flange contact on, and the
    Vermeulen-Johnson law where the scenario's creep law is the linear one; a saturating law the
    scenario (or ``--set``) chose is kept (issue 27, defect 1)."""
    out = {"contact.flange_contact": True}
    if s["contact.creep_law"] == "linear":
        out["contact.creep_law"] = "vermeulen-johnson"
    return out


def resolved_scenario(args):
    """The scenario of the command line with the simulation options applied."""
    s = scenario_from_args(args)
    over = simulation_overrides(args)
    if getattr(args, "nonlinear", False):
        over.update(nonlinear_overrides(s))
    if "simulation.dt_s" in over and not over["simulation.dt_s"] > 0:
        raise InputError(f"--dt {over['simulation.dt_s']!r} s must be > 0")
    return s.with_overrides(over) if over else s


def progress_bar(args, total: int, desc: str):
    """A tqdm bar on stderr when it is a terminal and --quiet is not given, else None."""
    import sys

    if getattr(args, "quiet", False) or getattr(args, "json", False) or not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    # the unit of what is counted: realisations "real", else the last word singular ("points" -> "point/s")
    unit = "real" if desc == "realisations" else desc.split()[-1].removesuffix("s")
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, leave=False)


@contextlib.contextmanager
def progress(args, desc: str, total: int = 1):
    """``with progress(args, "figures", 11) as step: ... step(done, total)``: a bar (:func:`progress_bar`)
    that callers advance by ``(done, total)``, closed at the end; a no-op without a terminal or with
    --quiet/--json."""
    bar = progress_bar(args, total, desc)

    def step(done: int, total: int | None = None) -> None:
        if bar is not None:
            if total is not None:
                bar.total = total
            bar.n = done
            bar.refresh()

    try:
        yield step
    finally:
        if bar is not None:
            bar.close()


def outputs_option(p) -> None:
    """``--outputs NAME,...|all`` (simulation.outputs)."""
    from simulator.model.outputs import DEFAULT_OUTPUTS

    p.add_argument("--outputs", metavar="NAME,...|all",
                   help="outputs to compute and store (simulation.outputs; default "
                        f"{','.join(DEFAULT_OUTPUTS)}); 'all', output names, or quantities without their "
                        "location (guiding_force = front and rear); 'bogie predict --outputs all' lists them")


def parse_speeds(text: str, option: str = "--speeds") -> list[float]:
    """START:STOP:STEP in km/h (inclusive) as a list; one line on a malformed or empty range."""
    try:
        parts = [float(v) for v in text.split(":")]
    except ValueError:
        parts = []
    if len(parts) != 3 or not all(v == v and abs(v) != float("inf") for v in parts):
        raise InputError(f"{option} {text!r} must be START:STOP:STEP in km/h, e.g. 100:250:10")
    start, stop, step = parts
    if start <= 0 or stop <= 0:
        raise InputError(f"{option} {text!r}: speeds must be > 0 km/h")
    if step == 0 or (stop - start) * step < 0:
        raise InputError(f"{option} {text!r}: the step {step:g} does not lead from {start:g} to {stop:g} km/h")
    n = int((stop - start) / step + 1e-9)
    if n + 1 > 10_000:
        raise InputError(f"{option} {text!r} gives {n + 1} speeds; at most 10000")
    return [start + i * step for i in range(n + 1)]


@contextlib.contextmanager
def stop_on_signals():
    """SIGINT and SIGTERM stop a run at its next chunk (or sweep point); yields the poll.

    The handlers are those :func:`simulator.interrupts.install` put in place when
    the command started (installed here for the length of the run when it did
    not): the run stops at its next chunk and leaves its partial file; a second
    signal stops at once.
    """
    from simulator import interrupts

    own = not interrupts.installed()
    if own:
        interrupts.install()
    try:
        with interrupts.polling() as poll:
            yield poll
    finally:
        if own:
            interrupts.uninstall()


def run_with_progress(args, plan, output=None, *, welch: bool = False, on_open=None):
    """Run a plan in process (:func:`simulator.workflows.runs.run_planned`) with a progress bar and
    SIGINT/SIGTERM stopping at the next chunk; (EnsembleResult, WelchAccumulator or None)."""
    from simulator.workflows.runs import run_planned

    bar = progress_bar(args, plan.realisations, "realisations")
    stored = {"done": 0}  # realisations in the file: progress follows the writer's end of each block

    def on_progress(done):
        stored["done"] = done
        if bar is not None:
            bar.n = done
            bar.refresh()

    try:
        with stop_on_signals() as interrupted:
            return run_planned(plan, output, welch=welch, threads=getattr(args, "threads", None),
                               progress=on_progress, interrupted=interrupted, on_open=on_open)
    except KeyboardInterrupt as exc:
        if output is not None and getattr(output, "path", None) and not exc.args:
            # what is safe, and how to go on (issue 28): main prints it on the one line it writes
            from pathlib import Path

            from simulator.io.files import partial_path

            if Path(output.path).exists() and not partial_path(output.path).exists():  # after the last poll
                raise KeyboardInterrupt(f"the run had finished: {str(output.path)!r} is complete") from None
            raise KeyboardInterrupt(f"{stored['done']} of {plan.realisations} realisations are stored in "
                                    f"{str(partial_path(output.path))!r}; the same command with --resume continues "
                                    "the run") from None
        raise
    finally:
        if bar is not None:
            bar.close()
