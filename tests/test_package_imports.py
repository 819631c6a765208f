"""``import skpih`` gives every public name and module, each the object of
its defining module; the private layers import nothing above them
(``_utils`` and ``_kernels`` at the bottom, then ``_core``, then the public
modules; ``exceptions`` is a leaf every layer may use)."""

import ast
import json
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import pytest

import skpih
import skpih.experiments

PACKAGE = Path(skpih.__file__).resolve().parent

#: The packages whose ``__all__`` is the public API.
PUBLIC_PACKAGES = ("skpih", "skpih.barycenters", "skpih.classification",
                   "skpih.clustering", "skpih.datasets", "skpih.experiments",
                   "skpih.metrics", "skpih.model_selection",
                   "skpih.preprocessing", "skpih.quaternion", "skpih.rbf")


def test_import_skpih_alone_gives_every_public_name():
    """In a fresh interpreter, after ``import skpih`` and nothing else, every
    name of every public module's ``__all__`` is an attribute chain away."""
    code = textwrap.dedent(f"""
        import json
        import skpih
        missing = []
        for package in {list(PUBLIC_PACKAGES)!r}:
            module = skpih
            for part in package.split(".")[1:]:
                module = getattr(module, part)
            missing += [f"{{package}}.{{name}}" for name in module.__all__
                        if not hasattr(module, name)]
        print(json.dumps(missing))
    """)
    completed = subprocess.run([sys.executable, "-c", code], check=True,
                               capture_output=True, text=True)
    assert json.loads(completed.stdout.splitlines()[-1]) == []


@pytest.mark.parametrize("package", [skpih, skpih.experiments])
def test_every_public_name_resolves_and_is_listed(package):
    for name in package.__all__:
        getattr(package, name)  # raises AttributeError if it does not
        assert name in dir(package)


def test_a_name_is_the_object_of_its_defining_module():
    from skpih.classification._dtw import DBAPrototypeClassifier
    from skpih.classification._rbf import RBFWeightClassifier
    from skpih.clustering import dtw_kmeans
    from skpih.clustering._kmeans import DTWKMeans
    from skpih.experiments._report import reproduce

    assert skpih.DBAPrototypeClassifier is DBAPrototypeClassifier
    assert skpih.RBFWeightClassifier is RBFWeightClassifier
    assert skpih.DTWKMeans is DTWKMeans
    assert skpih.dtw_kmeans is dtw_kmeans
    assert skpih.experiments.reproduce is reproduce


def test_public_modules_are_attributes_of_the_package():
    from skpih import metrics

    assert skpih.metrics is metrics
    for name in skpih.__all__:
        value = getattr(skpih, name)
        if isinstance(value, types.ModuleType):
            assert value.__name__ == f"skpih.{name}"
            assert name in dir(skpih)


@pytest.mark.parametrize("package", [skpih, skpih.experiments])
def test_an_unknown_name_raises_attribute_error(package):
    with pytest.raises(AttributeError, match="has no attribute 'nothing'"):
        package.nothing  # noqa: B018
    assert not hasattr(package, "nothing")


def test_the_command_line_module_imports():
    completed = subprocess.run([sys.executable, "-c", "import skpih.cli"],
                               capture_output=True, text=True)
    assert completed.returncode == 0, completed.stderr


# ---------------------------------------------------------------- layers

#: Rank of each private layer; the public modules rank above them.
LAYERS = {"_utils": 0, "_kernels": 0, "_core": 1}
PUBLIC = 2


def _rank(module):
    """The layer of ``skpih.<...>``: ``exceptions`` is a leaf (rank 0)."""
    parts = module.split(".")
    if len(parts) < 2:
        return PUBLIC  # the package itself: everything
    if parts[1] == "exceptions":
        return 0
    return LAYERS.get(parts[1], PUBLIC)


def _imported(path, module):
    """The ``skpih`` modules that the file of ``module`` imports, anywhere
    in it (functions too), with their line numbers."""
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package.split(".")[:len(package.split(".")) - node.level + 1]
            if node.module:
                yield ".".join(base + [node.module]), node.lineno
            else:
                for alias in node.names:
                    yield ".".join(base + [alias.name]), node.lineno
        elif isinstance(node, ast.ImportFrom) and node.module and \
                node.module.split(".")[0] == "skpih":
            yield node.module, node.lineno
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "skpih":
                    yield alias.name, node.lineno


def _private_modules():
    """``{module name: file}`` of the private layers."""
    modules = {}
    for layer in LAYERS:
        for path in sorted((PACKAGE / layer).rglob("*.py")):
            parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
            modules[".".join(parts[:-1] if parts[-1] == "__init__"
                             else parts)] = path
    return modules


PRIVATE = _private_modules()


def test_the_private_layers_are_found():
    assert {"skpih._utils.validation", "skpih._kernels.sweep",
            "skpih._core.distances"} <= set(PRIVATE)


@pytest.mark.parametrize("module", list(PRIVATE))
def test_private_modules_import_nothing_above_their_layer(module):
    above = [f"{target} (line {line})"
             for target, line in _imported(PRIVATE[module], module)
             if _rank(target) > _rank(module)]
    assert above == []
