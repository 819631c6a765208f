"""Local Sphinx helpers of the skpih documentation.

* ``.. markdown-include:: path`` renders a results page written by a script
  of ``benchmarks/`` (headings, paragraphs, lists, pipe tables,
  images, code fences, inline code, links) without a Markdown parser
  dependency. A missing file renders a note that says how to produce it.
* ``.. error-catalogue::`` runs each bad input of its content through the
  function named in ``:call:`` and tabulates the exception it raises, so the
  messages shown are the ones the installed library gives.
* ``.. reproduce-tables::`` runs :func:`skpih.experiments.reproduce` with
  the defaults of ``skpih reproduce`` on the embedded data (``:preset:``
  ``paper`` or ``adverse``, ``:repeats:``, ``:jobs:``) and renders
  :func:`skpih.experiments.format_markdown` (without its title), so the
  numbers on the page are never typed in.
* ``.. model-card::`` renders its reStructuredText content with
  ``{preset.field}`` placeholders replaced by the values of
  :data:`skpih.datasets.PRESETS`.
* ``.. class-lead:: dotted.ClassName`` writes the first paragraph of a
  class's docstring, and ``.. attribute-summary:: dotted.ClassName``
  tabulates the ``Attributes``
  section of a class's numpydoc docstring (name, type, first sentence), for
  the summary at the top of a class page (``_templates/autosummary/class.rst``).
* :class:`GalleryOrder` orders the gallery from first steps to advanced
  (``within_subsection_order`` of sphinx-gallery), by :data:`GALLERY_ORDER`.
* At ``builder-inited`` the API reference (``api.rst``) is compared with the
  ``__all__`` of every public skpih module: a public name that the reference
  does not document is reported as a warning, which fails ``sphinx-build -W``.
"""

import importlib
import inspect
import pkgutil
import re
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import Directive, directives
from sphinx.util import logging

logger = logging.getLogger(__name__)

_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_IMAGE = re.compile(r"^!\[([^\]]*)\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)\s*$")
_TABLE_RULE = re.compile(r"^\s*\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
_ADORNMENTS = "~^\"'+"


def _inline(text):
    """Convert Markdown inline markup (code, links) to reStructuredText."""
    parts = re.split(r"(`[^`]+`)", text)
    out = []
    for k, part in enumerate(parts):
        if k % 2:  # a code span
            before = "\\ " if out and re.search(r"\w$", out[-1]) else ""
            after = "\\ " if k + 1 < len(parts) and re.match(r"\w", parts[k + 1]) else ""
            out.append(f"{before}``{part[1:-1]}``{after}")
        else:
            out.append(re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r"`\1 <\2>`__", part))
    return "".join(out)


def _cell(text):
    """A table cell: inline markup converted, list markers escaped."""
    text = _inline(text)
    if not text:
        return " "
    if re.match(r"^([-*+]|\d+[.)]|#\.)(\s|$)", text):
        return "\\" + text
    return text


def _escape_enumerator(line):
    """Keep a leading ``(1)`` or ``2.`` (after a bullet) as text, not a list."""
    return re.sub(r"^(\s*(?:[-*+]\s+)?)(\(?\d+[.)])(?=\s)", r"\1\\\2", line)


def _split_row(line):
    line = line.strip()
    if line.startswith("|"):
        line = line[1:]
    if line.endswith("|"):
        line = line[:-1]
    return [cell.strip() for cell in line.split("|")]


def _image_path(path, md_dir, src_dir):
    if re.match(r"^[a-z]+://", path):
        return path
    target = (md_dir / path).resolve()
    try:
        return "/" + target.relative_to(src_dir).as_posix()
    except ValueError:
        return path


def _section_adornments(state):
    """Underline characters for the sections below the current one.

    reStructuredText ranks title styles by first use, so a Markdown heading
    must take the style the document already uses one level below the
    section it is included in (and new styles only below the deepest one).
    """
    memo = state.memo
    used = [style[-1] for style in memo.title_styles]
    below = used[memo.section_level:]
    fresh = [c for c in _ADORNMENTS + "`#*_" if c not in used]
    return below + fresh


def markdown_to_rst(text, md_dir, src_dir, adornments=_ADORNMENTS):
    """Convert the benchmark Markdown to reST lines; return (lines, images).

    ``adornments``: the underline characters of Markdown's heading levels,
    the highest level first (see :func:`_section_adornments`).
    """
    lines = text.splitlines()
    levels = sorted({len(m.group(1)) for m in map(_HEADING.match, lines) if m})
    adornment = {lvl: adornments[min(i, len(adornments) - 1)]
                 for i, lvl in enumerate(levels)}
    out, images, i = [], [], 0
    while i < len(lines):
        line = lines[i]
        heading = _HEADING.match(line)
        image = _IMAGE.match(line.strip())
        if line.strip().startswith("```"):
            out += ["", ".. code-block:: text", ""]
            i += 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                out.append("   " + lines[i])
                i += 1
            out.append("")
        elif heading:
            title = _inline(heading.group(2))
            out += ["", title, adornment[len(heading.group(1))] * len(title), ""]
        elif image:
            path = _image_path(image.group(2), md_dir, src_dir)
            images.append(path)
            out += ["", f".. image:: {path}", f"   :alt: {image.group(1)}",
                    "   :width: 100%", ""]
        elif (line.strip().startswith("|") and i + 1 < len(lines)
              and _TABLE_RULE.match(lines[i + 1])):
            header = _split_row(line)
            rows = []
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append(_split_row(lines[i]))
                i += 1
            out += ["", ".. list-table::", "   :header-rows: 1", ""]
            for row in [header] + rows:
                row = [_cell(c) for c in (row + [""] * len(header))[: len(header)]]
                out.append(f"   * - {row[0]}")
                out += [f"     - {cell}" for cell in row[1:]]
            out.append("")
            continue
        elif line.startswith(">"):
            out.append(_escape_enumerator(_inline(line.lstrip("> "))))
        else:
            out.append(_escape_enumerator(_inline(line)))
        i += 1
    return out, images


class MarkdownInclude(Directive):
    """Render a benchmark Markdown file (and optionally extra plots)."""

    required_arguments = 1
    option_spec = {"images": directives.unchanged}

    def run(self):
        env = self.state.document.settings.env
        src_dir = Path(env.srcdir).resolve()
        rel, path = env.relfn2path(self.arguments[0])
        path = Path(path)
        if not path.is_file():
            para = nodes.paragraph(text=(
                f"{Path(self.arguments[0]).name} is not in this checkout: the "
                "benchmark script that writes it produces it (benchmarks/"
                "README.md names the script of each page)."))
            return [nodes.note("", para)]
        env.note_dependency(rel)
        rst, images = markdown_to_rst(
            path.read_text(encoding="utf-8"), path.parent, src_dir,
            _section_adornments(self.state))
        pattern = self.options.get("images")
        if pattern:
            for extra in sorted(src_dir.glob(pattern.lstrip("/"))):
                ref = "/" + extra.relative_to(src_dir).as_posix()
                if ref not in images:
                    rst += ["", f".. image:: {ref}", f"   :alt: {extra.stem}",
                            "   :width: 100%", ""]
        self.state_machine.insert_input(rst, str(path))
        return []


class ErrorCatalogue(Directive):
    """Tabulate the errors raised for bad inputs.

    Options: ``:setup:`` Python statements run first, ``:call:`` an
    expression evaluating to the function to call. Content: one case per
    line, ``<python expression of the input> ;; <what it means>``.
    """

    has_content = True
    option_spec = {"setup": directives.unchanged, "call": directives.unchanged_required}

    def run(self):
        namespace = {}
        exec("import numpy as np\n" + self.options.get("setup", ""), namespace)
        func = eval(self.options["call"], namespace)
        rows = []
        for line in self.content:
            if not line.strip():
                continue
            expr, _, meaning = (part.strip() for part in line.partition(";;"))
            try:
                func(eval(expr, namespace))
            except (ValueError, TypeError) as exc:
                rows.append((expr, type(exc).__name__, str(exc), meaning))
            else:
                logger.warning(f"error-catalogue: {expr} raised no error.",
                               location=(self.state.document.settings.env.docname,
                                         self.lineno))
        rst = [".. rubric:: Attributes", "", ".. list-table::", "   :header-rows: 1", "   :widths: 25 10 40 25", "",
               "   * - input", "     - exception", "     - message", "     - meaning"]
        for expr, kind, message, meaning in rows:
            rst += [f"   * - ``{expr}``", f"     - ``{kind}``",
                    f"     - {_literal(message)}", f"     - {meaning}"]
        self.state_machine.insert_input(rst, self.state.document.current_source)
        return []


def _literal(text):
    """An inline literal of ``text`` that reST accepts whatever it contains."""
    text = " ".join(text.split()).replace("``", "` `")
    return f":code:`{text.replace('`', chr(92) + '`')}`"


class ReproduceTables(Directive):
    """Run the paper's experiment and render its tables."""

    option_spec = {"repeats": directives.positive_int,
                   "jobs": directives.positive_int,
                   "preset": lambda arg: directives.choice(
                       arg, ("paper", "adverse"))}

    def run(self):
        import time

        from skpih.experiments import format_markdown, reproduce

        env = self.state.document.settings.env
        if str(env.config.sphinx_gallery_conf.get("plot_gallery")) == "False":
            para = nodes.paragraph(text=(
                "This build skipped running the experiment "
                "(SKPIH_DOCS_PLOT_GALLERY=False); run `skpih reproduce` to "
                "see the tables."))
            return [nodes.note("", para)]

        start = time.perf_counter()
        results = reproduce(n_repeats=self.options.get("repeats", 20),
                            n_jobs=self.options.get("jobs", 1), progress=False,
                            preset=self.options.get("preset", "paper"))
        elapsed = time.perf_counter() - start
        logger.info(f"reproduce-tables: the experiment took {elapsed:.0f} s")
        text = format_markdown(results)
        lines = [line for line in text.splitlines()
                 if not re.match(r"^#\s", line)]
        rst, _ = markdown_to_rst("\n".join(lines), Path(env.srcdir),
                                 Path(env.srcdir),
                                 _section_adornments(self.state))
        self.state_machine.insert_input(rst, self.state.document.current_source)
        return []


def _documented_names(api_rst):
    """Fully qualified names listed in the autosummary blocks of ``api.rst``."""
    names, module, in_block = set(), None, False
    for line in api_rst.read_text(encoding="utf-8").splitlines():
        stripped = line.strip()
        match = re.match(r"^\.\. (?:current)?module:: (\S+)", stripped)
        if match:
            module, in_block = match.group(1), False
        elif stripped.startswith(".. autosummary::"):
            in_block = True
        elif in_block and line.startswith("   ") and stripped:
            if not stripped.startswith(":"):
                names.add(stripped if "." in stripped and stripped.startswith("skpih")
                          else f"{module}.{stripped}")
        elif in_block and stripped and not line.startswith(" "):
            in_block = False
    return names


def _resolve(qualname):
    """The object a dotted name documents (an attribute wins over a module).

    ``skpih.metrics.dtw`` is the function ``dtw`` of the package
    ``skpih.metrics``, although a submodule of that name exists too.
    """
    parts = qualname.split(".")
    for cut in range(len(parts) - 1, 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except (ImportError, AttributeError):
            continue
        return obj
    return importlib.import_module(qualname)


def check_api_coverage(app):
    """Warn about public skpih names that ``api.rst`` does not document."""
    import skpih

    api_rst = Path(app.srcdir) / "api.rst"
    documented = set()
    documented_names = _documented_names(api_rst)
    for qualname in documented_names:
        try:
            documented.add(id(_resolve(qualname)))
        except (ImportError, AttributeError):
            logger.warning(f"api.rst lists {qualname}, which does not exist.")
    modules = [skpih] + [
        importlib.import_module(info.name)
        for info in pkgutil.walk_packages(skpih.__path__, "skpih.")
        if not any(p.startswith("_") for p in info.name.split("."))
    ]
    for module in modules:
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name, None)
            if obj is None:
                logger.warning(f"{module.__name__}.__all__ names {name!r}, "
                               "which the module does not define.")
            elif name.startswith("__") or inspect.ismodule(obj):
                continue  # __version__, the subpackages skpih re-exports
            elif callable(obj) and id(obj) not in documented:
                logger.warning(f"{module.__name__}.{name} is public but not "
                               "in the API reference (docs/api.rst).")
            elif not callable(obj) and (module.__name__, name) not in {
                    (q.rpartition(".")[0], q.rpartition(".")[2])
                    for q in documented_names}:
                logger.warning(f"the constant {module.__name__}.{name} is "
                               "public but not in the API reference "
                               "(docs/api.rst).")


def _module_comment(modname, attr):
    """The ``#:`` comment of a constant that ``modname`` re-exports.

    autodoc reads ``#:`` comments from the module a constant is documented
    in (``skpih.datasets``), but they are written beside the definition in
    a private submodule (``skpih.datasets._simulator``): search the package's
    modules for the definition of the same object.
    """
    import sys

    from sphinx.pycode import ModuleAnalyzer
    from sphinx.pycode.parser import PycodeError

    target = getattr(sys.modules.get(modname), attr, None)
    for name in sorted(sys.modules):
        if name != modname and not name.startswith(modname.split(".")[0] + "."):
            continue
        module = sys.modules[name]
        if getattr(module, attr, None) is not target:
            continue
        try:
            docs = ModuleAnalyzer.for_module(name).find_attr_docs()
        except PycodeError:
            continue
        if ("", attr) in docs:
            return list(docs[("", attr)])
    return None


def document_constants(app, what, name, obj, options, lines):
    """Give a re-exported constant the ``#:`` comment of its definition."""
    if what != "data" or not name.startswith("skpih."):
        return
    modname, _, attr = name.rpartition(".")
    type_doc = (type(obj).__doc__ or "").strip().splitlines()[:1]
    if lines and [line.strip() for line in lines[:1]] != type_doc:
        return
    comment = _module_comment(modname, attr)
    if comment:
        lines[:] = comment
    else:
        logger.warning(f"the constant {name} has no #: comment at its "
                       "definition.")


#: sklearn's metadata-routing machinery: not part of skpih's API
_ROUTING = re.compile(r"^(set_\w+_request|get_metadata_routing)$")


def _sklearn_owner(class_path, member):
    """The public scikit-learn class whose ``member`` the skpih class at
    ``class_path`` inherits, or None when the member is skpih's own."""
    module_name, _, class_name = class_path.rpartition(".")
    try:
        cls = getattr(importlib.import_module(module_name), class_name)
    except (ImportError, AttributeError):
        return None
    for klass in cls.__mro__:
        if member in vars(klass):
            if not klass.__module__.startswith("sklearn"):
                return None
            break
    else:
        return None
    for klass in cls.__mro__:
        if (klass.__module__.startswith("sklearn")
                and not klass.__name__.startswith("_")
                and hasattr(klass, member)):
            return f"{klass.__module__}.{klass.__name__}"
    return None


def skip_sklearn_machinery(app, what, name, obj, skip, options):
    """Leave scikit-learn's metadata-routing methods, and the parameter
    constraints that ``fit`` checks, off the class pages."""
    if what == "class" and (_ROUTING.match(name) or name == "CONSTRAINTS"):
        return True
    return None


def link_sklearn_methods(app, what, name, obj, options, lines):
    """Replace the docstring of a method inherited from scikit-learn by its
    summary and a link to scikit-learn's documentation of it.

    scikit-learn's docstrings use its own labels, glossary and default role;
    the link keeps the full text one click away and these pages warning-free.
    """
    if what != "method" or not name.startswith("skpih."):
        return
    class_path, _, member = name.rpartition(".")
    owner = _sklearn_owner(class_path, member)
    if owner is None:
        return
    summary = next((line.strip() for line in lines if line.strip()), "")
    # scikit-learn's markup: :ref:`text <label>` -> text, `x` -> ``x``
    summary = re.sub(r":\w+:`([^`<]*?)\s*<[^>]*>`", r"\1", summary)
    summary = re.sub(r":\w+:`~?([^`]*)`", r"``\1``", summary)
    summary = re.sub(r"(?<![`:])`([^`]+)`(?!`)", r"``\1``", summary)
    lines[:] = [summary, "",
                f"Inherited from scikit-learn: see :meth:`{owner}.{member}`."]


def resolve_skpih_aliases(app, env, node, contnode):
    """Resolve a public skpih name documented under another public name.

    skpih re-exports its objects (``skpih.dba`` is
    ``skpih.barycenters.dba``, ``skpih.metrics.rbf_weight.cdist_rbf_weight``
    is ``skpih.metrics.cdist_rbf_weight``); a reference to either name links
    to the one page. A private name (a component starting with ``_``) is not
    resolved: public documentation must not point at it.
    """
    from sphinx.util.nodes import make_refnode

    target = node.get("reftarget", "")
    if node.get("refdomain") != "py" or not target.startswith("skpih."):
        return None
    if any(part.startswith("_") for part in target.split(".")):
        return None
    try:
        obj = _resolve(target)
    except (ImportError, AttributeError):
        return None
    domain = env.get_domain("py")
    cache = getattr(env, "_skpih_documented_ids", None)
    if cache is None or cache[0] != len(domain.objects):
        by_id = {}
        for name in domain.objects:
            if name.startswith("skpih."):
                try:
                    by_id.setdefault(id(_resolve(name)), name)
                except (ImportError, AttributeError):
                    pass
        cache = env._skpih_documented_ids = (len(domain.objects), by_id)
    name = cache[1].get(id(obj))
    if name is None:
        return None
    entry = domain.objects[name]
    return make_refnode(app.builder, node["refdoc"], entry.docname,
                        entry.node_id, contnode, name)


def _preset_value(value):
    """A preset field as text: ranges as ``a-b``, probabilities as a list."""
    if isinstance(value, dict):
        groups = {group: ", ".join(f"{mode} {p:.2g}" for mode, p in table.items())
                  for group, table in value.items()}
        if len(set(groups.values())) == 1:
            return next(iter(groups.values()))
        return "; ".join(f"{group}: {text}" for group, text in groups.items())
    if isinstance(value, tuple) and len(value) == 2 and all(
            isinstance(v, float) for v in value):
        return f"{value[0]:g}-{value[1]:g}" if value[0] != value[1] else f"{value[0]:g}"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


class ModelCard(Directive):
    """Render reStructuredText with the simulator presets' values filled in.

    ``{paper.peg_length}`` (any preset, any field) is replaced by the value
    of that field in :data:`skpih.datasets.PRESETS`, so the model card never
    shows a value the code does not use.
    """

    has_content = True

    def run(self):
        from skpih.datasets import PRESETS

        def fill(match):
            preset, field = match.group(1), match.group(2)
            if preset not in PRESETS or not hasattr(PRESETS[preset], field):
                raise self.error(f"model-card: unknown placeholder {match.group(0)}")
            return _preset_value(getattr(PRESETS[preset], field))

        text = re.sub(r"\{(\w+)\.(\w+)\}", fill, "\n".join(self.content))
        self.state_machine.insert_input(text.splitlines(),
                                        self.state.document.current_source)
        return []


#: The gallery's examples from first steps to advanced; an example not
#: listed comes after these, by file name.
GALLERY_ORDER = (
    "plot_getting_started.py",
    "plot_averaging.py",
    "plot_rbf_encoding.py",
    "plot_classification.py",
    "plot_novelty.py",
    "plot_dtw_alignment.py",
    "plot_multimodal.py",
    "plot_robot_io.py",
    "plot_gridsearch.py",
    "plot_tabular_rbf_weights.py",
    "plot_ucr_resampling_off.py",
)


class GalleryOrder:
    """Sort key of sphinx-gallery's ``within_subsection_order``: the position
    of an example's file name in :data:`GALLERY_ORDER`, unlisted files after
    the listed ones, by name."""

    def __init__(self, src_dir=None):
        self.src_dir = src_dir

    def __call__(self, filename):
        name = Path(filename).name
        if name in GALLERY_ORDER:
            return (GALLERY_ORDER.index(name), "")
        return (len(GALLERY_ORDER), name)

    def __repr__(self):  # sphinx-gallery shows it in its configuration
        return "GalleryOrder()"


def _first_sentence(lines):
    """The text of ``lines`` up to its first full stop, semicolon or colon
    outside literals and parentheses, ended with a full stop."""
    text = " ".join(line.strip() for line in lines).strip()
    depth, ticks = 0, 0
    for k, char in enumerate(text):
        if char == "`":
            ticks += 1
        elif ticks % 2:
            continue
        elif char in "([{":
            depth += 1
        elif char in ")]}":
            depth = max(0, depth - 1)
        elif (char in ".;:" and depth == 0
              and (k + 1 == len(text) or text[k + 1].isspace())
              and not re.search(r"\b(e\.g|i\.e|etc|vs|Eq)$", text[:k])):
            return text[:k] + "."
    return text


class ClassLead(Directive):
    """The first paragraph of a class's docstring, as a paragraph."""

    required_arguments = 1

    def run(self):
        try:
            cls = _resolve(self.arguments[0])
        except (ImportError, AttributeError):
            raise self.error(f"class-lead: no class {self.arguments[0]}")
        lead = (inspect.getdoc(cls) or "").split("\n\n")[0].strip()
        if not lead:
            return []
        self.state_machine.insert_input(lead.splitlines() + [""],
                                        self.state.document.current_source)
        return []


class AttributeSummary(Directive):
    """A table of the ``Attributes`` of a class's numpydoc docstring."""

    required_arguments = 1

    def run(self):
        from numpydoc.docscrape import NumpyDocString

        try:
            cls = _resolve(self.arguments[0])
        except (ImportError, AttributeError):
            raise self.error(f"attribute-summary: no class {self.arguments[0]}")
        doc = NumpyDocString(inspect.getdoc(cls) or "")
        attributes = doc["Attributes"]
        if not attributes:
            return []
        rst = [".. rubric:: Attributes", "", ".. list-table::", "   :header-rows: 1",
               "   :widths: 25 25 50", "   :class: skpih-attribute-summary", "",
               "   * - attribute", "     - type", "     - description"]
        for item in attributes:
            names = ", ".join(f"``{n.strip()}``" for n in item.name.split(","))
            kind = item.type.replace("|", "\\|") or " "
            # a method named without its class is the class's own
            text = re.sub(r":(meth|attr):`([A-Za-z_]\w*)`",
                          rf":\1:`~{self.arguments[0]}.\2`",
                          _first_sentence(item.desc))
            rst += [f"   * - {names}", f"     - {kind}", f"     - {text or ' '}"]
        self.state_machine.insert_input(rst, self.state.document.current_source)
        return []


def setup(app):
    app.add_directive("attribute-summary", AttributeSummary)
    app.add_directive("class-lead", ClassLead)
    app.add_directive("model-card", ModelCard)
    app.add_directive("markdown-include", MarkdownInclude)
    app.add_directive("error-catalogue", ErrorCatalogue)
    app.add_directive("reproduce-tables", ReproduceTables)
    app.connect("builder-inited", check_api_coverage)
    app.connect("autodoc-process-docstring", document_constants)
    # before numpydoc (priority 500) parses the sections
    app.connect("autodoc-process-docstring", link_sklearn_methods, priority=400)
    app.connect("autodoc-skip-member", skip_sklearn_machinery)
    app.connect("missing-reference", resolve_skpih_aliases)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
