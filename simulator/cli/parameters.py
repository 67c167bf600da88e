"""``bogie parameters``: the vehicle parameter set in use, with units and where each value comes from."""

from __future__ import annotations

from simulator.cli.common import emit


def register(sub, name):
    p = sub.add_parser(name, help="the parameters of the vehicle in use (vehicle.model): symbol, value, unit, meaning, "
                                  "source")
    p.add_argument("scenario", nargs="?", default=None, metavar="SCENARIO",
                   help="scenario TOML file or shipped name (default: the built-in Y32 at 200 km/h)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a parameter (k_x=10e6, SI units); repeatable")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("--quiet", action="store_true", help="no progress output (there is none)")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    return p


def run(args) -> int:
    from simulator.model.vehicles import VEHICLES
    from simulator.scenario import apply_overrides, canonical_key, load_scenario, parse_override

    base = load_scenario(args.scenario)
    s = apply_overrides(base, args.overrides)
    overridden = {canonical_key(parse_override(o)[0]) for o in args.overrides}
    if s.vehicle_name not in VEHICLES:  # described element by element in the scenario: no parameters
        v = s.vehicle_model
        payload = {"source": s.source, "vehicle": s.vehicle_name, "parameters": {},
                   "bodies": [b.name for b in v.bodies], "elements": [e.name for e in v.elements],
                   "wheelsets": [w.name for w in v.wheelsets]}
        emit(args, payload, f"vehicle {s.vehicle_name} ({s.source}) is described element by element: "
                            f"{len(v.bodies)} bodies, {len(v.elements)} elements, {len(v.wheelsets)} wheelsets; it "
                            "has no named parameters (change the scenario's tables)")
        return 0
    vt = VEHICLES[s.vehicle_name]
    values = s.vehicle_parameters
    rows = {}
    for name, (unit, doc, _, default) in vt.parameters.items():
        value = values[name]
        if f"vehicle.{name}" in overridden:
            source = "--set"
        elif value == default:  # the bogies' values are the paper's; the coach's own are example values
            source = "Y32 (the paper, section 3)" if name in VEHICLES["y32-bogie"].parameters \
                else "example value (issue 24)"
        else:
            source = base.source
        rows[name] = {"value": value, "unit": unit, "description": doc, "source": source}
    amplitude = s["contact.conicity_amplitude_m"]
    if amplitude and "gamma_e" in rows:  # the linear model's conicity comes from the profiles
        c = s.contact
        rows["gamma_e"].update(value=c.equivalent_conicity(), source=f"profiles at {amplitude * 1e3:g} mm "
                               "(contact.conicity_amplitude_m)")
    w = max(len(str(r["source"])) for r in rows.values())
    lines = [f"vehicle {s.vehicle_name} parameters ({s.source}; SI units; symbols of the paper, docs/model.md)",
             f"{'symbol':>8} {'value':>12} {'unit':>7}  {'source':<{w}}  meaning"]
    lines += [f"{n:>8} {r['value']:12.6g} {r['unit']:>7}  {r['source']:<{w}}  {r['description']}" for n, r in rows.items()]
    emit(args, {"source": s.source, "vehicle": s.vehicle_name, "parameters": rows}, "\n".join(lines))
    return 0
