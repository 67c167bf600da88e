"""Issue 28's small rough edges, each with a test that failed before its fix (checked on the old code)."""

from __future__ import annotations

import pytest

from simulator.cli import main


def test_an_unknown_option_is_named_once(capsys):
    # it said "bogie: error: bogie: unrecognized arguments: ..." (the program's name twice)
    assert main(["simulate", "--bogus"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "bogie: error: unrecognized arguments: --bogus"


@pytest.mark.parametrize("opt", ["--out", "--report"])
def test_an_empty_output_name_is_refused(opt, capsys):
    # --out '' was taken for "no --out" and the command ran without writing, silently
    argv = ["predict", opt, ""] if opt == "--out" else ["validate", "smoke", opt, ""]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert f"{opt} '' is empty" in err and len(err.splitlines()) == 1


def test_all_repeated_is_every_output():
    # "all,all" said "unknown output 'all' (known: 'all', ...)"
    from simulator.model.outputs import OUTPUTS, resolve_outputs

    assert resolve_outputs("all,all") == OUTPUTS
    assert resolve_outputs(["all", "guiding_force"]) == OUTPUTS


def test_a_byte_order_mark_is_not_an_invalid_statement(tmp_path):
    # a scenario saved with a UTF-8 BOM was "not valid TOML: Invalid statement (at line 1, column 1)"
    from simulator.scenario import load_scenario

    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbfspeed_km_h = 150.0\n")
    assert load_scenario(path)["speed_km_h"] == 150.0
