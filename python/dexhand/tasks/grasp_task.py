"""GraspTask: close on the object with the grasp reflex, then hold it (seed 004 sec. 6.1).

Mode changes are commands: the task watches the controller's status and sends them.
CLOSE ends when the thumb's normal force passes the threshold (status.closing_done);
HOLD then regulates the grip with the slip reflex on. A ``then`` callback can take over
after HOLD (e.g. to start MANIPULATE with a trajectory).
"""

from __future__ import annotations

import enum
from collections.abc import Callable

import dexhand


class Phase(enum.Enum):
    CLOSING = "closing"
    HOLDING = "holding"
    CUSTOM = "custom"


class GraspTask:
    """Drive ``controller`` through CLOSE -> HOLD (-> ``then``).

    Parameters
    ----------
    controller: the dexhand.GraspController to drive.
    close_timeout: seconds after which a CLOSE that never reached the threshold goes to
        HOLD anyway (the controller then keeps closing until it has a grasp).
    then: optional ``f(task, t)`` called every tick once holding for ``hold_before_then`` s.
    """

    def __init__(self, controller: dexhand.GraspController, close_timeout: float = 1.0,
                 then: Callable[["GraspTask", float], None] | None = None,
                 hold_before_then: float = 0.5):
        self.controller = controller
        self.close_timeout = close_timeout
        self.then = then
        self.hold_before_then = hold_before_then
        self.phase = Phase.CLOSING
        self.t_start: float | None = None
        self.t_hold: float | None = None
        self.events: list[dict] = []
        controller.set_mode(dexhand.Mode.CLOSE)

    def status(self) -> dexhand.ControllerStatus:
        """The controller's status after the last step (the one that step() read)."""
        return self._status if self._status is not None else self.controller.status()

    _status: dexhand.ControllerStatus | None = None

    def step(self, hand_state, object_state, t: float):
        if self.t_start is None:
            self.t_start = t
        cmd = self.controller.step(hand_state, object_state, t)
        st = self._status = self.controller.status()
        if self.controller.num_slip_events:
            self.events.extend(dict(e, t=t) for e in self.controller.slip_events())
            self.controller.clear_slip_events()
        if self.phase is Phase.CLOSING and (st.closing_done or t - self.t_start > self.close_timeout):
            self.controller.set_mode(dexhand.Mode.HOLD)
            self.phase = Phase.HOLDING
            self.t_hold = t
        elif (self.phase is Phase.HOLDING and self.then is not None
              and t - self.t_hold >= self.hold_before_then):
            self.phase = Phase.CUSTOM
        if self.phase is Phase.CUSTOM:
            self.then(self, t)
        return cmd
