"""``python -m busdyn ...`` and the ``busdyn`` console script of the wheel: the command line of
the Rust ``busdyn`` binary, run in-process by the very same code (same options, output and exit
codes)."""

from __future__ import annotations

import sys

from . import _core


def main() -> int:
    """Run ``busdyn`` with the process's arguments and return its exit code."""
    return _core.cli_main(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
