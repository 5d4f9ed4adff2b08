"""Editing the keys of a key-framed curve ``(times, values)``: the chosen key and its
controls, an edit validated by building its curve first, and the velocity / acceleration
panels under the curve that show its continuity at the keys.
"""

from __future__ import annotations

import numpy as np

from .. import plot
from ..plot import COLORS
from ._figure import SAMPLES, FigureExplorer, callback
from ._layout import Panel, num


def derivative_panels(vel_at, acc_at, sharex: str = "curve") -> dict[str, Panel]:
    """The velocity and acceleration panels (for ``_layout.place``) under ``sharex``."""
    return {
        "velocity": Panel(vel_at, ylabel="velocity", sharex=sharex, xticklabels=False),
        "acceleration": Panel(acc_at, xlabel="time t", ylabel="acceleration", sharex=sharex),
    }


class KeyedExplorer(FigureExplorer):
    """An explorer of a key-framed curve ``self.curve`` through ``(self.times, self.values)``.

    ``_key_fields`` names the controls that show the chosen key's (``self.key``) entries, as
    ``(control, array attribute)`` pairs; ``_apply(name=new value, ...)`` validates an edit of
    the attributes named in ``_state`` by building ``_curve_for(**state)`` first.
    """

    _key_fields: tuple = (("value", "values"),)
    _state: tuple = ("times", "values")
    #: controls that show one attribute of the state as it is: ``(control, attribute)`` pairs
    _shown_attributes: tuple = ()

    def _curve_for(self, **state):  # pragma: no cover - each explorer has one
        raise NotImplementedError

    def _show_key(self) -> None:
        """Show the chosen key and its entries on the controls, without their callbacks."""
        self._show_on("key", self.key)
        for control, array in self._key_fields:
            self._show_on(control, float(getattr(self, array)[self.key]))

    def _sync_controls(self) -> None:
        """Every control from the state (after a refused edit): the chosen key's entries and
        the attributes the other controls show."""
        self._show_key()
        for control, attribute in self._shown_attributes:
            self._show_on(control, getattr(self, attribute))

    @callback
    def _on_key(self, change) -> None:
        self.key = int(change["new"])
        self._show_key()
        self.update()

    def _apply(self, **changes) -> None:
        """Build the curve of the changed state first (the core validates it), then keep it."""
        state = {name: changes.get(name, getattr(self, name)) for name in self._state}
        curve = self._curve_for(**state)
        for name, value in state.items():
            setattr(self, name, value)
        self.curve = curve
        self._good_state()
        self.update()

    def _edited(self, array: str, value: float) -> np.ndarray:
        """A copy of ``self.<array>`` with the chosen key's entry set to ``value``."""
        edited = getattr(self, array).copy()
        edited[self.key] = float(value)
        return edited

    def _move_key(self, index: int, t: float, value: float) -> None:
        """Move key ``index`` to ``(t, value)``; the message says why it cannot (a key stays
        between its neighbours in time; otherwise the core's reason)."""
        times, values = self.times.copy(), self.values.copy()
        where = f"key {index} cannot move to t = {num(t, 2)}"
        before = times[index - 1] if index > 0 else -np.inf
        after = times[index + 1] if index + 1 < times.size else np.inf
        if np.isfinite(t) and not before < t < after:

            def key_at(k: int) -> str:
                return f"key {k} (t = {num(times[k], 2)})"

            if index == 0:
                reason = f"it must stay before {key_at(1)}"
            elif index + 1 == times.size:
                reason = f"it must stay after {key_at(index - 1)}"
            else:
                reason = f"it must stay between {key_at(index - 1)} and {key_at(index + 1)}"
            raise ValueError(f"{where}: {reason}")
        times[index], values[index] = t, value
        try:
            self._apply(times=times, values=values)
        except ValueError as error:
            raise ValueError(f"{where}: {error}") from error

    def _derivative_axes(self, vel, acc) -> None:
        """``self.vel`` and ``self.acc``: the derivative panels on these axes, with key lines."""
        self.vel = plot.DerivativeAxes(vel, key_times=self.times)
        self.acc = plot.DerivativeAxes(acc, colors=(COLORS["acceleration"],), key_times=self.times)

    def _set_derivatives(self) -> None:
        """Sample ``self.curve``'s first and second derivatives into the two panels."""
        samples = plot.PiecewiseSamples(self.times, SAMPLES)
        gapped_times = samples.gapped_times
        for order, panel in enumerate((self.vel, self.acc), start=1):
            derivative = self.curve.derivative(samples.times, order)
            panel.set_data(gapped_times, samples.gapped(derivative))
            panel.keys.set_times(self.times)
