"""`python -m shgen`. A signal that comes while the command line is still being imported ends
the process at once, quietly and with the code of a stop: nothing has been opened yet."""

import os
import signal

# SIGINT first: Python's own handler (KeyboardInterrupt, with a traceback) is there from the
# start, and a process that is seen catching SIGTERM has replaced it already.
signal.signal(signal.SIGINT, lambda *_: os._exit(128 + signal.SIGINT))
signal.signal(signal.SIGTERM, lambda *_: os._exit(128 + signal.SIGTERM))

from shgen.cli import run  # noqa: E402

run()
