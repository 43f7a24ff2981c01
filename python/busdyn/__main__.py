"""``python -m busdyn ...`` and the ``busdyn`` console script of the wheel: the command line of
the Rust ``busdyn`` binary, run in-process by the very same code (same options, output and exit
codes)."""

from __future__ import annotations

import signal
import sys

from . import _core


def main() -> int:
    """Run ``busdyn`` with the process's arguments and return its exit code."""
    # A job started with `&` by a script without job control inherits SIGINT ignored; the
    # binary installs its handler regardless, so the command from the wheel does too (Python's
    # own handler, which the extension turns into the CLI's interruption).
    signal.signal(signal.SIGINT, signal.default_int_handler)
    return _core.cli_main(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
