"""Issue 27, defect 1: ``--nonlinear`` means the scenario's nonlinear contact, or the defaults where it
names none; it never replaces a creep law the user chose (it used to run Vermeulen-Johnson whatever
``contact.creep_law`` said, in simulate, assess and bifurcation)."""

from __future__ import annotations

import json

import pytest

from simulator.cli import main


@pytest.mark.parametrize("argv", [
    ["simulate", "smoke", "--nonlinear", "--json", "--quiet"],
    ["bifurcation", "--nonlinear", "--speeds", "150:160:10", "--json", "--quiet"],
])
@pytest.mark.parametrize("law, expected", [(None, "vermeulen-johnson"), ("polach", "polach"),
                                           ("vermeulen-johnson", "vermeulen-johnson")])
def test_nonlinear_keeps_the_chosen_law(argv, law, expected, capsys):
    extra = [] if law is None else ["--set", f"contact.creep_law={law}"]
    assert main(argv + extra) == 0
    contact = json.loads(capsys.readouterr().out)["contact"]
    # the default law only where none was chosen; the flange is on either way
    assert contact["creep_law"] == expected and contact["flange_contact"] is True


def test_a_scenario_files_law_is_kept(tmp_path, capsys):
    path = tmp_path / "polach.toml"
    path.write_text('[contact]\ncreep_law = "polach"\npolach_k_a = 1.0\npolach_k_s = 0.4\n'
                    '[simulation]\nduration_s = 1.0\nwarm_up_s = 0.5\nrealisations = 2\n')
    assert main(["simulate", str(path), "--nonlinear", "--json", "--quiet"]) == 0
    contact = json.loads(capsys.readouterr().out)["contact"]
    assert (contact["creep_law"], contact["polach_k_s"], contact["flange_contact"]) == ("polach", 0.4, True)
