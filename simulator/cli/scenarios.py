"""``bogie scenarios``: the scenarios shipped with the package, listed or copied out."""

from __future__ import annotations

from simulator.cli.common import emit


def register(sub, name):
    p = sub.add_parser(name, help="list the shipped scenarios, or copy one (with the files it names) to a directory")
    p.add_argument("name", nargs="?", metavar="NAME", help="a shipped scenario (every command also takes NAME "
                   "where it takes SCENARIO)")
    p.add_argument("--out", metavar="DIR", help="copy NAME.toml and the profile or PSD table it names into DIR")
    p.add_argument("--force", action="store_true", help="overwrite files already in DIR")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("--quiet", action="store_true", help="no progress output (there is none)")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    return p


def _summary(path) -> str:
    """The first comment line of a scenario file (what it is)."""
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            return line.lstrip("# ").strip()
    return ""


def run(args) -> int:
    from simulator.errors import InputError
    from simulator.scenario import load_scenario, shipped_name, shipped_scenarios

    shipped = shipped_scenarios()
    if args.name is None:
        if args.out:
            raise InputError("--out needs a NAME: bogie scenarios NAME --out DIR")
        rows = {n: _summary(p) for n, p in shipped.items()}
        w = max(map(len, rows), default=4)
        emit(args, {"scenarios": rows},
             "\n".join(f"{n:<{w}}  {d}" for n, d in rows.items())
             + "\n(run one by name, e.g. bogie simulate smoke; copy one out: bogie scenarios NAME --out DIR)")
        return 0
    name = shipped_name(args.name)
    if name not in shipped:
        raise InputError(f"no shipped scenario {args.name!r}; shipped: {', '.join(shipped)}")
    src = shipped[name]
    if not args.out:
        emit(args, {"name": name, "text": src.read_text(encoding="utf-8")}, src.read_text(encoding="utf-8").rstrip())
        return 0
    from pathlib import Path

    from simulator.io.files import check_output_dir

    out = check_output_dir(args.out)
    s = load_scenario(src)
    files = [(src, out / src.name)]
    for key in ("track.file", "track.psd_file"):
        if s[key]:  # relative to the scenario, as load_scenario resolved it: kept at the same place
            rel = Path(s[key]).relative_to(src.parent)
            files.append((src.parent / rel, out / rel))
    for _, dst in files:
        if dst.exists() and not args.force:
            raise InputError(f"{str(dst)!r} exists; use --force to overwrite it")
    import shutil

    for s_path, dst in files:
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(s_path, dst)
    written = [str(d) for _, d in files]
    emit(args, {"name": name, "written": written}, "wrote " + ", ".join(written))
    return 0
