"""The product speaks of itself only.

Its text (the README, the documentation pages and examples, the generated
results pages, the docstrings and comments of ``skpih/``, the benchmarks and
the tests) says what the package does, not how it was developed: no tracker
numbers, no acceptance verdicts, no talk of an earlier model or a former
rule, no anecdotes about how loaded a machine was during a run, no history
words. Each rule is a specific phrase with word boundaries, so that
legitimate uses pass: a target variable ``y``, ``data.target``, "met" inside
``metric`` or ``method``, a ``#`` comment, a hex colour.
"""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: (name, pattern): what is refused, each with the reason in its name
RULES = [
    # a tracker number: "issue 14", "issues #3", "PR 12", "#14" in prose
    ("tracker number",
     re.compile(r"\b(?:issues?|pull requests?|PRs?|tickets?|bugs?)\s*#?\d+\b",
                re.IGNORECASE)),
    ("tracker number",
     re.compile(r"(?<![\w\"'&/=#:;.\-\[])#\d{1,5}\b(?![0-9a-fA-F])")),
    # an acceptance verdict
    ("acceptance verdict",
     re.compile(r"\btargets?\s*(?:<=|>=|<|>|≤|≥|==?)\s*\d", re.IGNORECASE)),
    ("acceptance verdict",
     re.compile(r"\btargets?\s*:\s*(?:at most|at least|under|below|above|"
                r"within|less than|more than)\b", re.IGNORECASE)),
    ("acceptance verdict",
     re.compile(r"\b(?:targets?|goals?|requirements?|criteri(?:on|a)|bars?|"
                r"budgets?|thresholds?)\b[^.\n|]{0,40}?\b(?:(?:was|were|is|are|"
                r"not|been)\s+)+met\b", re.IGNORECASE)),
    ("acceptance verdict",
     re.compile(r"(?:^|[|(\[:;,]\s*|\*\*)(?:not\s+)?met(?:\s*[|)\]:;,.]|\*\*|\s*$)",
                re.IGNORECASE | re.MULTILINE)),
    ("acceptance verdict", re.compile(r"\bverdicts?\b", re.IGNORECASE)),
    # a former state of the product
    ("earlier model or former rule",
     re.compile(r"\b(?:earlier|former|previous|old|older|prior)\s+(?:models?|"
                r"rules?|versions?|behaviou?rs?|defaults?|implementations?|"
                r"releases?|snapshots?|api|names?|parameters?|code)\b",
                re.IGNORECASE)),
    ("earlier model or former rule",
     re.compile(r"\b(?:development|dev)\s+snapshots?\b", re.IGNORECASE)),
    # how loaded the machine was during a run
    ("machine-load anecdote",
     re.compile(r"\b(?:in\s+an?\s+)?(?:slower|faster|busier|quieter|busy|"
                r"loaded)\s+(?:phase|period|machine|host|moment)\b",
                re.IGNORECASE)),
    ("machine-load anecdote",
     re.compile(r"\b(?:machine|host|computer|vm|virtual machine)\s+(?:was|is|"
                r"got|being)\s+(?:\w+\s+)?(?:loaded|busy|slow|slower|idle|"
                r"contended)\b", re.IGNORECASE)),
    ("machine-load anecdote",
     re.compile(r"\b(?:other programs|other processes|other engineers)\s+"
                r"(?:kept|were|made)\b", re.IGNORECASE)),
    ("machine-load anecdote",
     re.compile(r"\b(?:idle|busy)\s+(?:\S+\s+){0,2}machine\b", re.IGNORECASE)),
    ("machine-load anecdote",
     re.compile(r"\bspeed\s+var(?:ied|ies)\b", re.IGNORECASE)),
    # history words
    ("history word", re.compile(r"\bno\s+longer\b", re.IGNORECASE)),
    ("history word", re.compile(r"\b(?:previously|formerly)\b", re.IGNORECASE)),
    ("history word",
     re.compile(r"\buntil\s+this\s+(?:version|release|change)\b", re.IGNORECASE)),
    ("history word", re.compile(r"\bused\s+to\s+be\b", re.IGNORECASE)),
    ("history word",
     re.compile(r"\b(?:has|have)\s+been\s+(?:removed|renamed|replaced|dropped|"
                r"deprecated)\b", re.IGNORECASE)),
]

#: files that are the product's text
SUFFIXES = {".rst", ".md", ".py", ".txt"}
#: folders of build output, caches and data, not text anyone wrote
SKIP_DIRS = {"_build", "auto_examples", "generated", "_inventories", "_static",
             "__pycache__", ".hypothesis", ".pytest_cache", "msg"}


def product_files():
    files = [ROOT / "README.md"]
    for top in ("docs", "examples", "skpih", "benchmarks", "tests"):
        for path in sorted((ROOT / top).rglob("*")):
            if (path.is_file() and path.suffix in SUFFIXES
                    and not SKIP_DIRS.intersection(path.relative_to(ROOT).parts)
                    and path.resolve() != Path(__file__).resolve()):
                files.append(path)
    return [path for path in files if path.is_file()]


def findings(text):
    """``(line number, rule, matched text)`` of every refused phrase."""
    found = []
    for name, pattern in RULES:
        for match in pattern.finditer(text):
            line = text.count("\n", 0, match.start()) + 1
            found.append((line, name, match.group(0).strip()))
    return sorted(set(found))


@pytest.mark.parametrize("text", [
    "see issue 14", "fixed in #14, as planned", "PR 7 changed it",
    "run time: 12 s (target <= 20 s)", "target: at most 30 s",
    "the target was met", "| dba-dtw | 12.1 | not met |", "Verdict: met.",
    "the earlier model of the simulator", "the former rule of 'auto'",
    "development snapshots before temperature scaling",
    "measured in a slower phase of the VM", "on a busy machine",
    "the machine was loaded by other jobs", "an idle 2-core x86-64 machine",
    "whose speed varied by 20 % within a day",
    "other programs kept busy", "it no longer clones", "as previously",
    "until this version, the averages", "the parameter has been removed",
])
def test_each_rule_refuses_its_phrase(text):
    assert findings(text), text


@pytest.mark.parametrize("text", [
    "the target variable y", "data.target holds the labels", "y = data.target",
    "X, y = db.data, db.target", "targets of the regression",
    "the metric and the method", "parametrization", "metres", "metadata",
    "# 1. Record corrections", "# %%", "color='#000000'", "#: a constant",
    "ax.plot(x, y, '#1f77b4')", "novelty_alpha, the target false-alarm rate",
    "the files of earlier saves are deleted", "a load average of 2.3",
    "the longer series", "issue a warning", "issues a CalibrationWarning",
    "arr[#1]", "## Heading", "each pair they met in many splits",
    "the meter", "one calibration target per point",
])
def test_legitimate_text_passes(text):
    assert not findings(text), findings(text)


def test_the_product_text_speaks_of_the_product_only():
    problems = []
    for path in product_files():
        text = path.read_text(encoding="utf-8", errors="replace")
        for line, rule, phrase in findings(text):
            problems.append(f"{path.relative_to(ROOT)}:{line}: {rule}: {phrase!r}")
    assert not problems, "\n".join(problems)
