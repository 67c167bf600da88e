"""The model seam: what the ensemble engine advances.

The engine (:func:`simulator.engine.ensemble.run_ensemble`) knows nothing of
matrices or contact laws. It asks :func:`build_model` for a :class:`Model` of
the plan and calls :meth:`Model.advance` on lanes of realisations, chunk by
chunk of track input; the model fills the requested outputs and accumulates
their sums of squares. The linear model (:class:`LinearModel`) runs the
state-space kernels of :mod:`simulator.engine.methods`; a nonlinear contact
model is a second implementation of the same interface.
"""

from __future__ import annotations

import dataclasses
from typing import Optional, Protocol

import numpy as np


class Model(Protocol):
    """A model the engine can advance over lanes of realisations.

    Attributes
    ----------
    outputs : tuple of Output
        The outputs it fills, in the order of the ``out`` and ``sumsq`` rows.
    samples_per_step : int
        Track samples per time step (the grid is dx = V dt / s).
    dt : float
        Time step [s].
    """

    outputs: tuple
    samples_per_step: int
    dt: float

    def advance(self, eta: np.ndarray, n_a: int, x: np.ndarray, n_steps: int, *, out=None, states=None,
                sumsq=None, vmax=None, threads: Optional[int] = None):
        """Advance the lanes of ``x`` (12, L) by ``n_steps`` steps on the track rows ``eta`` (n_x, L).

        ``out`` (n_steps, n_y, L) and ``states`` (n_steps, 12, L) receive the
        outputs and states at the start of every step (None: not wanted);
        ``sumsq`` (n_y, L) accumulates the squares of the outputs; ``vmax``
        (2, L) the running maxima of ``|y_i - eta_i|`` and ``|y_i'/V - alpha_i|`` (the
        validity warnings). Realisation l's numbers depend on nothing but its own lane.
        """


@dataclasses.dataclass(frozen=True)
class LinearModel:
    """The paper's linear model, discretised (:func:`simulator.engine.integrators.discretise`)."""

    discretisation: object

    @property
    def outputs(self) -> tuple:
        return self.discretisation.outputs

    @property
    def samples_per_step(self) -> int:
        return self.discretisation.samples_per_step

    @property
    def dt(self) -> float:
        return self.discretisation.dt

    @property
    def description(self) -> str:
        d = self.discretisation
        return f"linear, {d.method}" + (f" ({d.form} kernel)" if d.method == "exact" else "")

    def advance(self, eta, n_a, x, n_steps, *, out=None, states=None, sumsq=None, vmax=None, threads=None):
        from simulator.engine.integrators import advance

        return advance(self.discretisation, eta, n_a, x, n_steps, out=out, states=states, sumsq=sumsq, vmax=vmax,
                       threads=threads)


def build_model(plan) -> Model:
    """The :class:`Model` of a :class:`~simulator.engine.plan.RunPlan`: linear unless its contact is not."""
    contact = getattr(plan, "contact", None)
    if contact is not None and not contact.is_linear:
        from simulator.engine.nonlinear import NonlinearModel

        return NonlinearModel(plan.params, plan.speed, contact, plan.dt, plan.outputs)
    from simulator.engine.integrators import discretise

    return LinearModel(discretise(plan.state_space, plan.dt, plan.method))
