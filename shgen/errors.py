"""The exceptions that reach the user: a one-line error (exit code 2), or a stop by signal."""

import signal


class ShgenError(Exception):
    """Bad input or an impossible request: the message is printed as one line, exit code 2."""

    def __init__(self, message: str) -> None:
        super().__init__(" ".join(message.split()))


class VariantRefused(ShgenError):
    """One variant (a form at an order and precision) cannot be written, though the map can: a
    measurement of many variants leaves it out and says so; emit refuses it."""


class Stopped(BaseException):
    """SIGTERM or SIGINT: unwind at once, as Ctrl-C would, so that nothing half-written is left
    and no `except Exception` on the way (a probe's own error handling) mistakes it for a failure.
    The process exits 128 + the signal's number (143, 130)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        return 128 + self.signum
