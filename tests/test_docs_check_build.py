"""Tests of docs/_ext/check_build.py, the CI check of the built HTML."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def check_build():
    spec = importlib.util.spec_from_file_location(
        "check_build", ROOT / "docs" / "_ext" / "check_build.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _build(tmp_path, check_build, *, drop_method=None, examples=True,
           ran=True, missing_page=None):
    for name, methods in check_build.REQUIRED.items():
        page = tmp_path / "generated" / f"{name}.html"
        page.parent.mkdir(parents=True, exist_ok=True)
        ids = "".join(f'<dt id="{name}.{m}">{m}</dt>' for m in methods
                      if m != drop_method)
        if examples and name in check_build.WITH_EXAMPLES:
            ids += ('<h2>Examples using</h2>'
                    '<a href="../auto_examples/plot_getting_started.html">x</a>')
        page.write_text(f"<html>{ids}</html>", encoding="utf-8")
    for name in check_build.PAGES:
        if name != missing_page:
            (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / name).write_text("<html></html>", encoding="utf-8")
    example, expected = check_build.GETTING_STARTED
    (tmp_path / example).parent.mkdir(parents=True, exist_ok=True)
    (tmp_path / example).write_text(
        f"<pre>{expected if ran else 'Traceback'}</pre>", encoding="utf-8")
    return tmp_path


def test_a_complete_build_passes(tmp_path, check_build):
    assert check_build.problems(_build(tmp_path, check_build)) == []
    assert check_build.main([str(tmp_path)]) == 0


@pytest.mark.parametrize("defect, message", [
    ({"drop_method": "predict_proba"}, "no entry for the method predict_proba"),
    ({"examples": False}, "no 'Examples using' section"),
    ({"ran": False}, "did it run?"),
    ({"missing_page": "faq.html"}, "faq.html: missing"),
])
def test_each_defect_is_reported(tmp_path, check_build, defect, message):
    found = check_build.problems(_build(tmp_path, check_build, **defect))
    assert any(message in line for line in found), found
    assert check_build.main([str(tmp_path)]) == 1
