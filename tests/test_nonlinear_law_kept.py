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


def test_allow_unstable_is_refused_with_a_nonlinear_contact(capsys):
    # Issue 27, defect 4: at 300 km/h --allow-unstable --nonlinear stopped every realisation at t = 0 (NaN r.m.s.,
    # "hunting: 0 of 4") where the same run without the option hunts: refused in one line, exit 2.
    assert main(["simulate", "smoke", "--nonlinear", "--allow-unstable", "--speed", "300", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert "--allow-unstable does not apply to a nonlinear contact" in err and len(err.splitlines()) == 1


def test_the_free_wheelset_is_accepted_and_has_klingels_frequency(capsys):
    # Issue 27, defect 6: k_x = k_y = c_x = c_y = 0 (Klingel's free wheelset) was refused as "out of range".
    # Accepted now; at low speed the wheelsets' kinematic mode oscillates at Klingel's
    # w = V sqrt(gamma_e / (e r)) (docs/model.md, eq. (1)); the inertia shifts it by O((V/V_ref)^2): measured
    # 3.4e-9 relative at 1 m/s, so 1e-6 bounds it. The free wheelset is not asymptotically stable, and every
    # command that needs a stationary response says so in one line.
    import math

    import numpy as np

    from simulator.model.parameters import Y32
    from simulator.model.stability import eigenvalues

    p = Y32.replace(k_x=0.0, k_y=0.0, c_x=0.0, c_y=0.0)
    V = 1.0
    lam = eigenvalues(p, V)
    klingel = V * math.sqrt(p.gamma_e / (p.e * p.r))
    nearest = lam[np.argmin(np.abs(lam.imag - klingel))]
    assert abs(nearest.imag / klingel - 1) < 1e-6
    free = ["--set", "k_x=0", "--set", "k_y=0", "--set", "c_x=0", "--set", "c_y=0"]
    assert main(["modes", *free, "--speed", "3.6", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["stable"] is False
    for argv in (["predict", *free, "--speed", "18"], ["simulate", *free, "--speed", "18", "--warm-up", "1",
                                                     "--duration", "1", "--realisations", "2", "--quiet"]):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert "not stable at 18 km/h" in err and len(err.splitlines()) == 1
