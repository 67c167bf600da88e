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


# --------------------------------------------------------------------------- defect 2: the law's linearisation

def test_the_linear_model_of_a_saturating_law_is_its_linearisation_in_force():
    # Issue 27, defect 2. Polach with k_A = 1, k_S = 0.4 has g'(0) = (k_A + k_S)/2 = 0.7: its straight
    # run is the linear model with kappa x 0.7, which loses stability at 190.99 km/h (the issue's
    # 191.0), not at the paper's 258.85. Independent check, by the nonlinear simulation itself: on
    # the up branch (the straight run kicked by 10 um at every speed) the motion stays at the kick's
    # size at 186 km/h and grows into the limit cycle at 196 km/h.
    from simulator.analysis.bifurcation import bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32
    from simulator.model.stability import critical_speed

    c = Contact(creep_law="polach", polach_k_a=1.0, polach_k_s=0.4, flange_contact=True)
    assert c.initial_slope == pytest.approx(0.7, rel=1e-15)
    expected = critical_speed(Y32.replace(kappa=0.7 * Y32.kappa), v_max=900 / 3.6).speed
    assert expected * 3.6 == pytest.approx(191.0, abs=0.05)
    b = bifurcation(Y32, c, [186 / 3.6, 196 / 3.6], resolution_km_h=5.0)
    assert b.linear_critical_speed == expected
    up = {round(p.speed * 3.6): p for p in b.branches["up"]}
    assert up[186].amplitude_m < 2e-5 and up[196].limit_cycle
    assert any("g'(0) = 0.7" in n for n in b.notes)
    # the laws whose initial slope is 1 keep the paper's model (the same object: the same bits)
    assert Contact(creep_law="vermeulen-johnson").linearised(Y32) is Y32


def test_a_run_of_a_saturating_law_says_which_linear_model_it_references(capsys):
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import apply_overrides, load_scenario

    s = apply_overrides(load_scenario("smoke"), ["contact.creep_law=polach", "contact.polach_k_s=0.4",
                                                 "contact.flange_contact=true", "speed_km_h=150"])
    plan = plan_from_scenario(s)
    assert plan.linear_params.kappa == pytest.approx(0.7 * s.vehicle.kappa, rel=1e-15)
    assert plan.critical_speed * 3.6 == pytest.approx(190.99, abs=0.01)
    assert any("linearisation in force" in n for n in plan.notes)
    # the sigma_min of the warm-up is that model's: its slowest decay rate at 150 km/h (stable there),
    # below the paper's model's (the creep damping is 0.7 times as large)
    import numpy as np

    from simulator.model.stability import eigenvalues

    assert plan.sigma_min == pytest.approx(float(np.min(-plan.eigenvalues.real)), rel=1e-12) and plan.sigma_min > 0
    assert plan.sigma_min < float(np.min(-eigenvalues(s.vehicle, 150 / 3.6).real))


# --------------------------------------------------------------------------- defect 3: a self-sustained cycle

@pytest.fixture(scope="module")
def fold():
    """The paper's bogie's nonlinear critical speed with the default nonlinear contact (VJ, flange): the
    bifurcation's down branch over 180-260 km/h (three speeds keep the cycle: the refinement must start
    below the lowest of them), refined to a 1 km/h bracket (195.6 km/h at 0.5 km/h)."""
    from simulator.analysis.bifurcation import bifurcation
    from simulator.model.contact import Contact
    from simulator.model.parameters import Y32

    b = bifurcation(Y32, Contact(creep_law="vermeulen-johnson", flange_contact=True),
                    [v / 3.6 for v in (180, 200, 230, 260)], resolution_km_h=1.0)
    assert sum(p.limit_cycle for p in b.branches["down"] if round(p.speed * 3.6) in (200, 230, 260)) == 3
    return b.nonlinear_critical_speed * 3.6, b.resolution * 3.6


@pytest.mark.parametrize("track", [["track.level=high"], ["track.level=high", "track.sigma_d1_m=0.003"]])
def test_below_the_nonlinear_critical_speed_nothing_hunts_on_any_track(fold, track, capsys):
    # Expected, by construction: on ideal track below the fold no limit cycle exists, so every
    # continuation decays below the 0.5 mm threshold: 0 realisations hunt, on the high ORE level and on
    # a track 3 mm (D1) rough, while the track itself pushes some into flange-contact episodes (the old
    # count, which is not zero there: the test is not vacuous).
    v_nl, bracket = fold
    assert 193.0 < v_nl < 198.0
    speed = v_nl - bracket - 4.0   # 191.0 km/h (fold 195.6, bracket 0.63)
    args = ["simulate", "--nonlinear", "--speed", f"{speed:.3f}", "--realisations", "16", "--duration", "20",
            "--json", "--quiet"]
    for t in track:
        args += ["--set", t]
    assert main(args) == 0
    h = json.loads(capsys.readouterr().out)["hunting"]
    assert h["hunted"] == 0 and h["flange_contact_episodes"]["count"] > 0, h["flange_contact_episodes"]
    assert h["continuation"]["realisations"] == 16 and h["continuation"]["cost_s"] < 5.0


def test_above_the_nonlinear_critical_speed_the_continued_cycles_stay(fold, capsys):
    # the other side (the issue: "most runs hunting at 210 km/h"): 14 km/h above the fold on the high
    # level, the episodes' cycles sustain themselves in most realisations
    v_nl, _ = fold
    assert main(["simulate", "--nonlinear", "--speed", "210", "--realisations", "16", "--duration", "20",
                 "--set", "track.level=high", "--json", "--quiet"]) == 0
    h = json.loads(capsys.readouterr().out)["hunting"]
    assert 210 > v_nl + 10 and h["hunted"] > 8
    assert set(h["hunted_realisations"]) & set(h["flange_contact_episodes"]["realisations"])


def test_the_continuation_decides_on_a_known_state():
    # A state on the limit cycle at 215 km/h stays (amplitude ~ 8 mm); the same state at 185 km/h, below
    # the fold, decays below the threshold within the continuation (independent of any track).
    from simulator.analysis.hunting import Continuation
    from simulator.engine.plan import plan_from_scenario
    from simulator.scenario import apply_overrides, load_scenario

    import numpy as np

    out = {}
    for v in (185.0, 215.0):
        s = apply_overrides(load_scenario("smoke"), ["contact.creep_law=vermeulen-johnson",
                                                     "contact.flange_contact=true", f"speed_km_h={v}"])
        c = Continuation(plan_from_scenario(s))
        x0 = np.zeros((12, 2))
        x0[[2, 4], 0] = 0.009  # both wheelsets 9 mm out: on the flange
        sustained, amp = c.sustained(x0)
        out[v] = (sustained, amp)
        assert not sustained[1] and amp[1] == 0.0   # at rest it stays at rest
    assert out[215.0][0][0] and out[215.0][1][0] > 5e-3
    assert not out[185.0][0][0] and out[185.0][1][0] < 5e-4
