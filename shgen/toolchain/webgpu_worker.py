"""The WebGPU worker: runs WGSL harnesses for shgen.toolchain.webgpu in a process of its own.

Requests come on stdin and replies go to stdout, each a length-prefixed pickle: ("describe",)
answers (adapter in words, offers shader-f16); ("run", source, normals, uploads) answers the
RGB blocks. naga rejecting the module answers ("failure", its message); any other failure
("error", its one line)."""

from __future__ import annotations

import sys

from shgen.errors import ShgenError
from shgen.toolchain import webgpu
from shgen.toolchain.tools import ToolFailure


def main() -> int:
    requests, replies = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # nothing else may write into the replies
    while True:
        try:
            request = webgpu.receive(requests)
        except EOFError:
            return 0
        try:
            if request[0] == "describe":
                answer: object = webgpu.describe_adapter()
            else:
                answer = webgpu.run_here(*request[1:])
            webgpu.send(replies, ("ok", answer))
        except ToolFailure as failure:  # naga rejected the module: a validation failure
            webgpu.send(replies, ("failure", str(failure)))
        except ShgenError as error:
            webgpu.send(replies, ("error", str(error)))


if __name__ == "__main__":
    raise SystemExit(main())
