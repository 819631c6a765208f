"""The getting-started page runs as written.

Its ``.. code-block:: python`` blocks, taken in order, are one script: it
creates its folder, writes the recordings and the manifest, and ends with a
first prediction, a saved model and a recognised new error type. The test
runs that script in a fresh interpreter (as a reader would), bounded in time,
and checks what the page says it does.
"""

import json
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "getting_started.rst"
#: the script compiles the numba kernels on a fresh cache
TIMEOUT_S = 600


def python_blocks(text):
    """The contents of the page's ``.. code-block:: python`` blocks, in order."""
    blocks, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        if re.match(r"^\s*\.\. code-block:: python\s*$", lines[i]):
            indent = len(lines[i]) - len(lines[i].lstrip())
            i += 1
            body = []
            while i < len(lines) and (not lines[i].strip() or
                                      len(lines[i]) - len(lines[i].lstrip()) > indent):
                body.append(lines[i])
                i += 1
            blocks.append(textwrap.dedent("\n".join(body)).strip("\n"))
        else:
            i += 1
    return blocks


def test_blocks_are_found():
    blocks = python_blocks(PAGE.read_text(encoding="utf-8"))
    assert len(blocks) >= 6
    assert all(block.strip() for block in blocks)
    # a block ends where the text goes on unindented
    assert not any(line.startswith(".. ")
                   for block in blocks for line in block.splitlines())


def test_extraction_keeps_blank_lines_inside_a_block():
    text = ("Text\n\n.. code-block:: python\n\n   a = 1\n\n   b = a\n\nMore text\n"
            "\n.. code-block:: bash\n\n   ls\n\n.. code-block:: python\n\n   c = b\n")
    assert python_blocks(text) == ["a = 1\n\nb = a", "c = b"]


def test_the_page_runs_as_one_script(tmp_path):
    script = "\n\n".join(python_blocks(PAGE.read_text(encoding="utf-8")))
    report = textwrap.dedent("""
        import json as _json
        _json.dump({
            "first": str(clf.predict([new])[0]),
            "new_type": str(new_type),
            "answers": [str(a) for a in answers],
            "classes": [str(c) for c in clf.classes_],
            "unseen_type": unseen_type,
            "folder": str(folder),
            "model": str(model_file),
        }, open(REPORT, "w"))
    """)
    path = tmp_path / "getting_started.py"
    path.write_text(f"REPORT = {str(tmp_path / 'report.json')!r}\n{script}\n{report}",
                    encoding="utf-8")
    try:
        run = subprocess.run([sys.executable, str(path)], capture_output=True,
                             text=True, timeout=TIMEOUT_S, cwd=tmp_path)
    except subprocess.TimeoutExpired:
        pytest.fail(f"the getting-started script ran longer than {TIMEOUT_S} s")
    assert run.returncode == 0, run.stderr[-3000:]
    done = json.loads((tmp_path / "report.json").read_text())
    # it made its own folder with the recordings and their manifest
    folder = Path(done["folder"])
    assert (folder / "manifest.csv").is_file()
    assert len(list(folder.glob("correction_*.csv"))) > 0
    # a first prediction, a saved model, a recognised new error type
    assert done["first"] == done["new_type"]
    assert Path(done["model"]).is_file()
    assert sum(a == "novel" for a in done["answers"]) > len(done["answers"]) / 2
    assert done["unseen_type"] in done["classes"]
