"""The ``exactstreet`` console script of the interpreter running the tests.

The script is looked for where pip puts it for this interpreter (``sysconfig``'s scripts
directory: ``<venv>/bin``), not on ``PATH``: a run whose venv is not activated would otherwise
skip these tests, or run another installation's ``exactstreet`` (a pyenv shim, say) and report
its failures as ours."""

from __future__ import annotations

import os
import sysconfig
from pathlib import Path


def console_script() -> str | None:
    """The path of this interpreter's ``exactstreet`` script, or ``None`` when it is not
    installed (``pip install -e .`` installs it)."""
    scripts = Path(sysconfig.get_path("scripts"))
    for name in ("exactstreet", "exactstreet.exe"):
        path = scripts / name
        if path.is_file() and os.access(path, os.X_OK):
            return str(path)
    return None
