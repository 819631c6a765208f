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


def _theme(check_build, drop=None):
    return "".join(f"<div {marker}></div>" for what, marker in
                   check_build.THEME.items() if what != drop)


def _build(tmp_path, check_build, *, drop_method=None, examples=True,
           ran=True, missing_page=None, summary=True, summary_after=False,
           attributes=True, theme_drop=None):
    for name, methods in check_build.REQUIRED.items():
        page = tmp_path / "generated" / f"{name}.html"
        page.parent.mkdir(parents=True, exist_ok=True)
        table = ('<table class="autosummary longtable table">'
                 + "".join(f'<a href="#{name}.{m}">{m}</a>' for m in methods)
                 + "</table>") if summary else ""
        if attributes and name in check_build.WITH_ATTRIBUTES:
            table += '<table class="skpih-attribute-summary"></table>'
        ids = f'<dt id="{name}">class</dt>' + "".join(
            f'<dt id="{name}.{m}">{m}</dt>' for m in methods if m != drop_method)
        body = ids + table if summary_after else table + ids
        if examples and name in check_build.WITH_EXAMPLES:
            body += ('<h2>Examples using</h2>'
                     '<a href="../auto_examples/plot_getting_started.html">x</a>')
        page.write_text(f"<html>{_theme(check_build, theme_drop)}{body}</html>",
                        encoding="utf-8")
    for name in check_build.PAGES:
        if name != missing_page:
            (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / name).write_text("<html></html>", encoding="utf-8")
    (tmp_path / "index.html").write_text(
        f"<html>{_theme(check_build, theme_drop)}</html>", encoding="utf-8")
    example, expected = check_build.GETTING_STARTED
    (tmp_path / example).parent.mkdir(parents=True, exist_ok=True)
    (tmp_path / example).write_text(
        f'<pre>print("{expected}")</pre><div class="sphx-glr-script-out">'
        f"<pre>{expected if ran else 'Traceback'}</pre></div>", encoding="utf-8")
    return tmp_path


def test_a_complete_build_passes(tmp_path, check_build):
    assert check_build.problems(_build(tmp_path, check_build)) == []
    assert check_build.main([str(tmp_path)]) == 0


@pytest.mark.parametrize("defect, message", [
    ({"drop_method": "predict_proba"}, "no entry for the method predict_proba"),
    ({"examples": False}, "no 'Examples using' section"),
    ({"ran": False}, "did it run?"),
    ({"missing_page": "faq.html"}, "faq.html: missing"),
    ({"missing_page": "user_guide/dask.html"}, "user_guide/dask.html: missing"),
    ({"summary": False}, "no summary table of the methods"),
    ({"summary_after": True}, "no summary table of the methods"),
    ({"attributes": False}, "no summary table of the attributes"),
    ({"theme_drop": "navigation bar"}, "index.html: no navigation bar"),
    ({"theme_drop": "'On this page' table of contents"},
     "DBAPrototypeClassifier.html: no 'On this page' table of contents"),
])
def test_each_defect_is_reported(tmp_path, check_build, defect, message):
    found = check_build.problems(_build(tmp_path, check_build, **defect))
    assert any(message in line for line in found), found
    assert check_build.main([str(tmp_path)]) == 1
