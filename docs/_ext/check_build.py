"""Check the built HTML documentation: class pages list their methods.

Run after ``sphinx-build -b html docs BUILD`` as
``python docs/_ext/check_build.py BUILD``. It checks what a silently
missing autosummary template once hid: the page of
:class:`skpih.classification.DBAPrototypeClassifier` must document its
methods (``fit``, ``predict``, ``predict_proba``, ...) and end with an
"Examples using" section that links to at least one gallery example; the
other class pages must document the methods of their class; the pages of
the user's first steps (getting started, its gallery example with its
output, choosing a configuration, FAQ, glossary, changelog, how to cite)
must exist. Exit status 1 with one line per problem.
"""

import re
import sys
from pathlib import Path

#: class page -> methods it must document
REQUIRED = {
    "skpih.classification.DBAPrototypeClassifier": (
        "fit", "partial_fit", "predict", "predict_proba", "decision_function",
        "transform", "score_samples", "novelty_pvalues"),
    "skpih.classification.RBFWeightClassifier": (
        "fit", "partial_fit", "predict", "predict_proba", "score_samples"),
    "skpih.preprocessing.RBFResampler": ("fit", "transform"),
    "skpih.preprocessing.RBFWeightEncoder": ("fit", "transform"),
    "skpih.clustering.DTWKMeans": ("fit", "predict", "transform"),
    "skpih.model_selection.LeaveTypesOut": ("split", "get_n_splits"),
}
#: class pages that must have an "Examples using" section with a link
WITH_EXAMPLES = ("skpih.classification.DBAPrototypeClassifier",)
#: pages a newcomer is sent to from the start page
PAGES = ("getting_started.html", "user_guide/choosing.html", "faq.html",
         "glossary.html", "changelog.html", "citing.html")
#: the gallery example that the getting-started page runs, and a line of
#: the output it must show (it ran to the end)
GETTING_STARTED = ("auto_examples/plot_getting_started.html",
                   "recognised as new")


def problems(build):
    found = []
    for name, methods in REQUIRED.items():
        page = Path(build) / "generated" / f"{name}.html"
        if not page.is_file():
            found.append(f"{page}: missing")
            continue
        html = page.read_text(encoding="utf-8")
        for method in methods:
            if f'id="{name}.{method}"' not in html:
                found.append(f"{page.name}: no entry for the method {method}")
        if name in WITH_EXAMPLES:
            section = html.partition("Examples using")[2]
            if not section:
                found.append(f"{page.name}: no 'Examples using' section")
            elif not re.search(r'href="[^"]*auto_examples/plot_\w+\.html', section):
                found.append(f"{page.name}: the 'Examples using' section "
                             "links to no example")
    for name in PAGES:
        if not (Path(build) / name).is_file():
            found.append(f"{name}: missing")
    example, expected = GETTING_STARTED
    page = Path(build) / example
    if not page.is_file():
        found.append(f"{example}: missing")
    elif expected not in page.read_text(encoding="utf-8"):
        found.append(f"{example}: its output lacks {expected!r} (did it run?)")
    return found


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python docs/_ext/check_build.py BUILD_DIR")
        return 2
    found = problems(argv[0])
    for line in found:
        print(line)
    if not found:
        print(f"check_build: {len(REQUIRED)} class pages document their methods; "
              f"the getting-started example ran; {len(PAGES)} help pages present")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
