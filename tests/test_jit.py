"""The source files a compiled function's cache is keyed on (papa_analysis.jit)."""

from __future__ import annotations

import pytest

from papa_analysis import jit


def relative(module: str) -> set[str]:
    return {p.relative_to(jit.ROOT).as_posix() for p in jit.source_files(jit.ROOT / module)}


def test_the_kernel_depends_on_the_model_it_inlines():
    files = relative("simulate/kernel.py")
    assert {"simulate/kernel.py", "model/equations.py", "model/decision.py"} <= files
    assert "model/movement.py" in files  # movement_step, and through it equations 1-2
    assert not any(f.startswith(("io/", "stats/", "report/", "cli/")) for f in files)


def test_the_key_changes_with_any_of_those_files(tmp_path, monkeypatch):
    package = tmp_path / "pkg"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "__init__.py").write_text("")
    (package / "sub" / "low.py").write_text("K = 1\n")
    (package / "top.py").write_text(f"from {jit.PACKAGE}.sub.low import K\n")
    monkeypatch.setattr(jit, "ROOT", package)  # a stand-in package with two modules
    assert {p.name for p in jit.source_files(package / "top.py")} == {"top.py", "low.py"}
    first = jit.source_key.__wrapped__(package / "top.py")  # uncached: the files change
    (package / "sub" / "low.py").write_text("K = 2\n")
    assert jit.source_key.__wrapped__(package / "top.py") != first


def test_python_only_checks_from_python_and_compiles_to_nothing():
    from numba import njit

    from papa_analysis.errors import InputError
    from papa_analysis.inputs import check_numbers
    from papa_analysis.model.equations import decision_rate, pass_drive

    with pytest.raises(InputError, match="decision_rate: x: expected a real number"):
        decision_rate(None, 0.1)
    assert jit.python_only(check_numbers) is check_numbers  # idempotent
    compiled = njit(lambda x, a: decision_rate(x, a) + pass_drive(0.9, 0.6, 1.4, 4.0))
    assert compiled(0.5, 0.1) == decision_rate(0.5, 0.1) + pass_drive(0.9, 0.6, 1.4, 4.0)
