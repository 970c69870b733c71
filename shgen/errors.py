"""The one exception type that reaches the user as a single line on stderr (exit code 2)."""


class ShgenError(Exception):
    """Bad input or an impossible request: the message is printed as one line, exit code 2."""

    def __init__(self, message: str) -> None:
        super().__init__(" ".join(message.split()))
