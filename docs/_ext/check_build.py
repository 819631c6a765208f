"""Check the built HTML documentation: class pages list their methods.

Run after ``sphinx-build -b html docs BUILD`` as
``python docs/_ext/check_build.py BUILD``. It checks what a silently
missing autosummary template would hide: the page of
:class:`skpih.classification.DBAPrototypeClassifier` must document its
methods (``fit``, ``predict``, ``predict_proba``, ...) and end with an
"Examples using" section that links to at least one gallery example; every
class page must document the methods of its class and open with the
summary table of its methods (linked to their entries, before the class's
own documentation) and, where the class has fitted attributes, of those;
the pages carry pydata-sphinx-theme's navigation bar and "On this page"
table of contents; the pages of the user's first steps (getting started,
its gallery example with its output, choosing a configuration, running on
a dask cluster, FAQ, glossary, changelog, how to cite) must exist. Exit
status 1 with one line per problem.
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
#: class pages whose summary must also tabulate fitted attributes
WITH_ATTRIBUTES = ("skpih.classification.DBAPrototypeClassifier",
                   "skpih.classification.RBFWeightClassifier")
#: pages a newcomer is sent to from the start page
PAGES = ("getting_started.html", "user_guide/choosing.html",
         "user_guide/dask.html", "faq.html", "glossary.html", "changelog.html",
         "citing.html")
#: markers of pydata-sphinx-theme: the top navigation bar (checked on the
#: start page and on every class page) and the page's table of contents
#: (on every class page; the start page has no sections)
THEME = {"navigation bar": 'class="bd-navbar-elements navbar-nav"',
         "'On this page' table of contents": 'class="page-toc'}
#: the gallery example that the getting-started page runs, and a line of
#: the output it must show (it ran to the end)
GETTING_STARTED = ("auto_examples/plot_getting_started.html",
                   "recognised as new")


def _summary_problems(page, name, methods, html):
    """The summary tables at the top of a class page."""
    found = []
    start = html.find(f'id="{name}"')  # the class's own documentation
    table = re.search(r'<table class="[^"]*autosummary[^"]*".*?</table>', html,
                      re.DOTALL)
    if table is None or (start != -1 and table.start() > start):
        return [f"{page}: no summary table of the methods before the class's "
                "documentation"]
    for method in methods:
        if f'href="#{name}.{method}"' not in table.group(0):
            found.append(f"{page}: the summary table does not link to {method}")
    if name in WITH_ATTRIBUTES:
        attributes = html.find("skpih-attribute-summary")
        if attributes == -1 or (start != -1 and attributes > start):
            found.append(f"{page}: no summary table of the attributes before "
                         "the class's documentation")
    return found


def _theme_problems(page, html, which=tuple(THEME)):
    return [f"{page}: no {what} (pydata-sphinx-theme)"
            for what, marker in THEME.items()
            if what in which and marker not in html]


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
        found += _summary_problems(page.name, name, methods, html)
        found += _theme_problems(page.name, html)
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
    index = Path(build) / "index.html"
    if not index.is_file():
        found.append("index.html: missing")
    else:
        found += _theme_problems("index.html", index.read_text(encoding="utf-8"),
                                 ("navigation bar",))
    example, expected = GETTING_STARTED
    page = Path(build) / example
    if not page.is_file():
        found.append(f"{example}: missing")
    else:
        # the printed output, not the source code that prints it
        outputs = re.findall(r'class="sphx-glr-script-out.*?</pre>',
                             page.read_text(encoding="utf-8"), re.DOTALL)
        if not any(expected in output for output in outputs):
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
