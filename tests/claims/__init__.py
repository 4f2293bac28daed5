"""The paper's claims as properties (one module per claim id of docs/design.md section 3).

The project root goes on ``sys.path`` so that ``proofs`` (the dossier's derivations, not an
installed package) imports under plain ``pytest`` as well as ``python3 -m pytest``.
"""

import sys
from pathlib import Path

_ROOT = str(Path(__file__).resolve().parents[2])
if _ROOT not in sys.path:
    sys.path.append(_ROOT)
