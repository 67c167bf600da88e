"""bogie-hunting: lateral running behaviour (hunting) of a railway bogie on random track.

The linear 6-DOF model of *On the bogie hunting in a track with random
irregularities* (Y32 bogie, ORE B176 alignment; ``docs/model.md``): stability,
the frequency-domain solution of any output, random track synthesis and a
time-domain ensemble engine. SI units throughout. See ``docs/architecture.md``
for the layers; the API reference is built from these docstrings by Sphinx (``docs/``).

``import simulator`` stays light: every name below but the first few is
imported from its module on first use, so numba, h5py, matplotlib and scipy
load only when a computation needs them.
"""

from simulator.errors import InputError
from simulator.model.parameters import PARAMETER_INFO, Y32, BogieParameters

__version__ = "0.1.0"

#: Public name -> the module that defines it (imported on first use).
_LAZY = {
    **dict.fromkeys(("mass_matrix", "damping_matrix", "stiffness_matrix", "input_matrix", "state_space",
                     "StateSpace", "COORDINATES"), "simulator.model.matrices"),
    **dict.fromkeys(("OUTPUTS", "DEFAULT_OUTPUTS", "Output", "resolve_outputs"), "simulator.model.outputs"),
    **dict.fromkeys(("eigenvalues", "modes", "critical_speed", "critical_speed_sweep"), "simulator.model.stability"),
    **dict.fromkeys(("frequency_response", "output_response", "output_psd", "output_rms", "rms_acceleration",
                     "acceleration_psd", "peak_frequency"), "simulator.model.frequency_response"),
    **dict.fromkeys(("get_psd", "OREPSD", "TabulatedPSD", "ScaledPSD", "SPECTRA"), "simulator.track.psd"),
    **dict.fromkeys(("track_quality", "scale_to_sigma"), "simulator.track.quality"),
    **dict.fromkeys(("SpectralTrack", "realisation_seeds"), "simulator.track.synthesis"),
    **dict.fromkeys(("METHODS",), "simulator.engine.methods"),
    **dict.fromkeys(("plan_run", "plan_from_scenario", "RunPlan"), "simulator.engine.plan"),
    **dict.fromkeys(("run_ensemble", "EnsembleResult"), "simulator.engine.ensemble"),
    **dict.fromkeys(("WelchAccumulator",), "simulator.signals.spectra"),
    **dict.fromkeys(("validate", "run_and_validate"), "simulator.analysis.validation"),
    **dict.fromkeys(("run_sweep", "read_sweep"), "simulator.analysis.sweep"),
    **dict.fromkeys(("load_scenario", "parse_scenario"), "simulator.scenario"),
    **dict.fromkeys(("open_run",), "simulator.io.runs"),
}

__all__ = ["BogieParameters", "InputError", "PARAMETER_INFO", "Y32", "__version__", *sorted(_LAZY)]


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'simulator' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
