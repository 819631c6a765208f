"""The packages ``skpih`` and ``skpih.experiments`` import their names on
first use (``skpih._lazy``): importing them, or the command line, imports
neither scikit-learn nor numba."""

import json
import subprocess
import sys
import textwrap

import pytest

import skpih
import skpih.experiments

_HEAVY = ("sklearn", "scipy", "numba", "pandas", "matplotlib")


def _modules_after(statement):
    code = textwrap.dedent(f"""
        import json, sys
        {statement}
        print(json.dumps(sorted(sys.modules)))
    """)
    completed = subprocess.run([sys.executable, "-c", code], check=True,
                               capture_output=True, text=True)
    return set(json.loads(completed.stdout))


@pytest.mark.parametrize("statement", [
    "import skpih",
    "import skpih.cli",
    "import skpih.experiments._workers",  # what the command starts first
])
def test_importing_the_package_imports_no_heavy_dependency(statement):
    modules = _modules_after(statement)
    assert not [m for m in _HEAVY if m in modules]


def test_a_name_imports_its_module_on_first_use():
    modules = _modules_after("from skpih import DBAPrototypeClassifier")
    assert {"sklearn", "skpih.classification"} <= modules


@pytest.mark.parametrize("package", [skpih, skpih.experiments])
def test_every_public_name_resolves_and_is_listed(package):
    for name in package.__all__:
        getattr(package, name)  # raises AttributeError if it does not
        assert name in dir(package)


def test_a_name_is_the_object_of_its_defining_module():
    from skpih.classification._dtw import DBAPrototypeClassifier
    from skpih.clustering import dtw_kmeans
    from skpih.experiments._report import reproduce

    assert skpih.DBAPrototypeClassifier is DBAPrototypeClassifier
    assert skpih.dtw_kmeans is dtw_kmeans
    assert skpih.experiments.reproduce is reproduce


def test_public_modules_are_attributes_of_the_package():
    from skpih import metrics

    assert skpih.metrics is metrics
    assert "metrics" in dir(skpih)


@pytest.mark.parametrize("package", [skpih, skpih.experiments])
def test_an_unknown_name_raises_attribute_error(package):
    with pytest.raises(AttributeError, match="has no attribute 'nothing'"):
        package.nothing  # noqa: B018
    assert not hasattr(package, "nothing")
