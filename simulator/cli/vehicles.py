"""``bogie vehicles``: the built-in vehicles, their bodies, coordinates, wheelsets and outputs."""

from __future__ import annotations

from simulator.cli.common import emit


def register(sub, name):
    p = sub.add_parser(name, help="the built-in vehicles (vehicle.model): bodies, coordinates, wheelsets, outputs")
    p.add_argument("vehicle", nargs="?", default=None, metavar="NAME",
                   help="one vehicle in full (its elements and outputs); default: a line each")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("--quiet", action="store_true", help="no progress output (there is none)")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    return p


def _describe(vt) -> dict:
    from simulator.model.vehicle import VehicleModel

    v = vt.make()
    m = VehicleModel(v)
    return {
        "name": vt.name, "summary": vt.summary, "source": vt.source,
        "coordinates": list(m.coordinates), "internal_states": list(m.internal_states), "states": m.n_states,
        "bodies": [{"name": b.name, "kind": b.kind, "mass_kg": b.mass, "yaw_inertia_kg_m2": b.yaw_inertia,
                    "roll_inertia_kg_m2": b.roll_inertia, "coordinates": list(b.coordinates)} for b in v.bodies],
        "elements": [{"name": e.name, "kind": e.kind, "axis": e.axis, "body_a": e.body_a, "point_a_m": list(e.point_a),
                      "body_b": e.body_b, "point_b_m": list(e.point_b), "stiffness_n_m": e.stiffness,
                      "damping_n_s_m": e.damping} for e in v.elements],
        "wheelsets": [{"name": w.name, "body": w.body, "x_m": w.x_m, "input": f"eta_{w.name}"} for w in v.wheelsets],
        "outputs": [{"name": o.name, "unit": o.unit, "long_name": o.long_name} for o in m.outputs],
        "default_outputs": list(m.default_outputs),
        "parameters": list(vt.parameters),
    }


def run(args) -> int:
    from simulator.model.vehicles import DEFAULT_VEHICLE, VEHICLES, get_vehicle_type

    if args.vehicle is not None:
        d = _describe(get_vehicle_type(args.vehicle))
        lines = [f"{d['name']}: {d['summary']}", f"  values: {d['source']}",
                 f"  {len(d['coordinates'])} coordinates: {', '.join(d['coordinates'])}",
                 f"  {len(d['internal_states'])} internal states" + (f": {', '.join(d['internal_states'])}"
                                                                     if d["internal_states"] else ""),
                 "  wheelsets: " + ", ".join(f"{w['name']} at x = {w['x_m']:+g} m" for w in d["wheelsets"]),
                 "  bodies:"]
        lines += [f"    {b['name']:<16} {b['kind']:<9} m = {b['mass_kg']:g} kg, coordinates {', '.join(b['coordinates'])}"
                  for b in d["bodies"]]
        lines.append(f"  elements ({len(d['elements'])}):")
        lines += [f"    {e['name']:<34} {e['kind']:<13} {e['axis']}  {e['body_a']} -> {e['body_b']}  "
                  f"k = {e['stiffness_n_m']:.4g} N/m, c = {e['damping_n_s_m']:.4g} N s/m" for e in d["elements"]]
        lines.append(f"  outputs ({len(d['outputs'])}; default {', '.join(d['default_outputs'])}):")
        lines += [f"    {o['name']:<34} {o['unit']:<6} {o['long_name']}" for o in d["outputs"]]
        lines.append(f"  parameters: {', '.join(d['parameters'])} (bogie parameters --set vehicle.model={d['name']})")
        emit(args, d, "\n".join(lines))
        return 0
    rows = [_describe(vt) for vt in VEHICLES.values()]
    lines = [f"{'name':<10} {'states':>6} {'wheelsets':>9}  summary"]
    lines += [f"{r['name']:<10} {r['states']:>6} {len(r['wheelsets']):>9}  {r['summary']}"
              + ("  [default]" if r["name"] == DEFAULT_VEHICLE else "") for r in rows]
    lines.append("(a scenario chooses one with [vehicle] model = NAME, or --set vehicle.model=NAME; "
                 "bogie vehicles NAME shows one in full)")
    emit(args, {"default": DEFAULT_VEHICLE, "vehicles": rows}, "\n".join(lines))
    return 0
