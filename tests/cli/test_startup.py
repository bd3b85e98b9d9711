"""What the ``papa`` command imports before doing anything (issue 17: start in a blink).

Each case runs in a fresh interpreter and reads ``sys.modules`` afterwards, so what earlier
tests imported cannot hide a heavy import.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import EXAMPLE

#: Libraries that take a noticeable part of a second (or several) to import.
HEAVY = ("numpy", "pandas", "pyarrow", "numba", "scipy", "sklearn", "matplotlib", "pingouin", "ot")
#: Subpackages of papa_analysis the command line may load without running an analysis.
LIGHT = {"papa_analysis", "papa_analysis.cli", "papa_analysis.errors"}

PROBE = """
import json, sys
from papa_analysis.cli import main
try:
    main(sys.argv[1:])
except SystemExit:
    pass
print(json.dumps(sorted(sys.modules)))
"""


def loaded_after(*argv: str) -> set[str]:
    """Modules loaded by ``papa ARGV`` in a fresh interpreter."""
    out = subprocess.run(
        [sys.executable, "-c", PROBE, *argv], capture_output=True, text=True, check=True
    )
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


def heavy(modules: set[str]) -> set[str]:
    return {m for m in modules if m.split(".")[0] in HEAVY}


@pytest.mark.parametrize("argv", [["--help"], ["--version"], ["simulate", "--help"], []])
def test_help_and_version_load_no_analysis_package(argv):
    modules = loaded_after(*argv)
    ours = {m for m in modules if m.startswith("papa_analysis")}
    assert {m for m in ours if not m.startswith("papa_analysis.cli.")} <= LIGHT
    assert not heavy(modules)


def test_importing_the_package_loads_no_subpackage():
    code = "import json, sys, papa_analysis; print(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    modules = set(json.loads(out.stdout))
    assert {m for m in modules if m.startswith("papa_analysis")} == {"papa_analysis"}
    assert not heavy(modules)


def test_validate_loads_neither_the_compiler_nor_the_analyses():
    modules = loaded_after("validate", str(EXAMPLE))
    assert not {m.split(".")[0] for m in heavy(modules)} & {"numba", "scipy", "sklearn"}
    assert not {m.split(".")[0] for m in heavy(modules)} & {"matplotlib", "pingouin", "ot"}
    assert not {
        m for m in modules if m.startswith(("papa_analysis.simulate", "papa_analysis.stats"))
    }
