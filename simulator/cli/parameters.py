"""``bogie parameters``: the vehicle parameter set in use, with units and where each value comes from."""

from __future__ import annotations

from simulator.cli.common import emit


def register(sub, name):
    p = sub.add_parser(name, help="the vehicle parameters in use: symbol, value, unit, meaning, source")
    p.add_argument("scenario", nargs="?", default=None, metavar="SCENARIO",
                   help="scenario TOML file or shipped name (default: the built-in Y32 at 200 km/h)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a parameter (k_x=10e6, SI units); repeatable")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    return p


def run(args) -> int:
    from simulator.model.parameters import PARAMETER_INFO, BogieParameters
    from simulator.scenario import apply_overrides, canonical_key, load_scenario, parse_override

    base = load_scenario(args.scenario)
    s = apply_overrides(base, args.overrides)
    overridden = {canonical_key(parse_override(o)[0]) for o in args.overrides}
    y32 = BogieParameters()
    rows = {}
    for name, (unit, doc, _) in PARAMETER_INFO.items():
        value = getattr(s.vehicle, name)
        if f"vehicle.{name}" in overridden:
            source = "--set"
        elif value == getattr(y32, name):
            source = "Y32 (the paper, section 3)"
        else:
            source = base.source
        rows[name] = {"value": value, "unit": unit, "description": doc, "source": source}
    w = max(len(str(r["source"])) for r in rows.values())
    lines = [f"vehicle parameters ({s.source}; SI units; symbols of the paper, docs/model.md)",
             f"{'symbol':>8} {'value':>12} {'unit':>7}  {'source':<{w}}  meaning"]
    lines += [f"{n:>8} {r['value']:12.6g} {r['unit']:>7}  {r['source']:<{w}}  {r['description']}" for n, r in rows.items()]
    emit(args, {"source": s.source, "parameters": rows}, "\n".join(lines))
    return 0
