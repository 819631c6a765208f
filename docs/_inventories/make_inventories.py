"""Write the intersphinx inventories that the documentation links through.

The documentation links to Python, numpy, scipy, scikit-learn, pandas,
matplotlib, joblib and tslearn with ``sphinx.ext.intersphinx``, but its build
must never need the network. So the inventories (``objects.inv`` files) are
part of the repository, one per project in this folder, and list only the
objects these pages refer to, each at its real address in that project's
online documentation (the base addresses are in ``intersphinx_mapping`` of
``docs/conf.py``, the paths below are relative to them, as in the projects'
own inventories).

After linking a name that is not listed (the build with ``nitpicky = True``
then fails with "reference target not found"), add it to ``OBJECTS`` and
run::

    pip install sphobjinv
    python docs/_inventories/make_inventories.py

sphobjinv is needed only to write the files, not to build the
documentation. ``--check`` compares the files with ``OBJECTS`` instead of
writing them (exit status 1 if they differ).
"""

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

# project key (as in intersphinx_mapping) -> (project name, version, objects)
# objects: (name, domain:role, path relative to the base address); "$" in a
# path stands for the name, as in Sphinx's own inventories.
_PY = "py:"
OBJECTS = {
    "python": ("Python", "3", [
        ("float", _PY + "class", "library/functions.html#$"),
        ("int", _PY + "class", "library/functions.html#$"),
        ("str", _PY + "class", "library/stdtypes.html#$"),
        ("tuple", _PY + "class", "library/stdtypes.html#$"),
        ("list", _PY + "class", "library/stdtypes.html#$"),
        ("dict", _PY + "class", "library/stdtypes.html#$"),
        ("ValueError", _PY + "exception", "library/exceptions.html#$"),
        ("TypeError", _PY + "exception", "library/exceptions.html#$"),
        ("FileNotFoundError", _PY + "exception", "library/exceptions.html#$"),
        ("ImportError", _PY + "exception", "library/exceptions.html#$"),
        ("UserWarning", _PY + "exception", "library/exceptions.html#$"),
        ("FutureWarning", _PY + "exception", "library/exceptions.html#$"),
        ("pickle", _PY + "module", "library/pickle.html#module-$"),
        ("warnings.filterwarnings", _PY + "function", "library/warnings.html#$"),
        ("pathlib.Path", _PY + "class", "library/pathlib.html#$"),
        ("types.MappingProxyType", _PY + "class", "library/types.html#$"),
        ("tempfile.TemporaryDirectory", _PY + "class", "library/tempfile.html#$"),
    ]),
    "numpy": ("NumPy", "stable", [
        ("numpy.ndarray", _PY + "class", "reference/generated/numpy.ndarray.html#$"),
        ("numpy.linalg.eigh", _PY + "function",
         "reference/generated/numpy.linalg.eigh.html#$"),
        ("numpy.random.RandomState", _PY + "class",
         "reference/random/legacy.html#$"),
        ("numpy.random.SeedSequence", _PY + "class",
         "reference/random/bit_generators/generated/numpy.random.SeedSequence.html#$"),
        ("numpy.random.SeedSequence.spawn", _PY + "method",
         "reference/random/bit_generators/generated/numpy.random.SeedSequence.spawn.html#$"),
    ]),
    "scipy": ("SciPy", "stable", [
        ("scipy.spatial.transform.Rotation", _PY + "class",
         "reference/generated/scipy.spatial.transform.Rotation.html#$"),
        *[(f"scipy.spatial.transform.Rotation.{method}", _PY + "method",
           f"reference/generated/scipy.spatial.transform.Rotation.{method}.html#$")
          for method in ("mean", "from_quat", "as_quat", "from_matrix")],
    ]),
    "sklearn": ("scikit-learn", "stable", [
        *[(name, _PY + role, f"modules/generated/{name}.html#$")
          for name, role in (
              ("sklearn.base.BaseEstimator", "class"),
              ("sklearn.base.ClassifierMixin", "class"),
              ("sklearn.base.ClusterMixin", "class"),
              ("sklearn.base.RegressorMixin", "class"),
              ("sklearn.base.TransformerMixin", "class"),
              ("sklearn.base.clone", "function"),
              ("sklearn.cluster.KMeans", "class"),
              ("sklearn.gaussian_process.GaussianProcessRegressor", "class"),
              ("sklearn.kernel_ridge.KernelRidge", "class"),
              ("sklearn.linear_model.LinearRegression", "class"),
              ("sklearn.linear_model.Ridge", "class"),
              ("sklearn.metrics.silhouette_score", "function"),
              ("sklearn.metrics.roc_auc_score", "function"),
              ("sklearn.metrics.ConfusionMatrixDisplay", "class"),
              ("sklearn.model_selection.GridSearchCV", "class"),
              ("sklearn.model_selection.StratifiedKFold", "class"),
              ("sklearn.model_selection.StratifiedShuffleSplit", "class"),
              ("sklearn.model_selection.cross_val_score", "function"),
              ("sklearn.model_selection.cross_val_predict", "function"),
              ("sklearn.neighbors.NearestCentroid", "class"),
              ("sklearn.pipeline.Pipeline", "class"),
              ("sklearn.utils.Bunch", "class"),
              ("sklearn.utils.check_random_state", "function"),
          )],
        *[(f"sklearn.base.{cls}.{method}", _PY + "method",
           f"modules/generated/sklearn.base.{cls}.html#$")
          for cls, method in (
              ("BaseEstimator", "get_params"),
              ("BaseEstimator", "set_params"),
              ("ClassifierMixin", "score"),
              ("RegressorMixin", "score"),
              ("ClusterMixin", "fit_predict"),
              ("TransformerMixin", "fit_transform"),
              ("TransformerMixin", "set_output"),
          )],
        ("sklearn.cluster.KMeans.transform", _PY + "method",
         "modules/generated/sklearn.cluster.KMeans.html#$"),
    ]),
    "pandas": ("pandas", "stable", [
        ("pandas.DataFrame", _PY + "class", "reference/api/pandas.DataFrame.html#$"),
        ("pandas.Series", _PY + "class", "reference/api/pandas.Series.html#$"),
        ("pandas.read_parquet", _PY + "function",
         "reference/api/pandas.read_parquet.html#$"),
    ]),
    "matplotlib": ("Matplotlib", "stable", [
        ("matplotlib.figure.Figure", _PY + "class",
         "api/_as_gen/matplotlib.figure.Figure.html#$"),
        ("matplotlib.axes.Axes", _PY + "class", "api/_as_gen/matplotlib.axes.Axes.html#$"),
        ("mpl_toolkits.mplot3d.axes3d.Axes3D", _PY + "class",
         "api/_as_gen/mpl_toolkits.mplot3d.axes3d.Axes3D.html#$"),
        ("mpl_toolkits.mplot3d.axes3d.Axes3D.set_box_aspect", _PY + "method",
         "api/_as_gen/mpl_toolkits.mplot3d.axes3d.Axes3D.set_box_aspect.html#$"),
    ]),
    "joblib": ("joblib", "stable", [
        ("joblib.Memory", _PY + "class", "generated/joblib.Memory.html#$"),
        ("joblib.dump", _PY + "function", "generated/joblib.dump.html#$"),
        ("joblib.load", _PY + "function", "generated/joblib.load.html#$"),
        ("joblib.parallel_backend", _PY + "function",
         "generated/joblib.parallel_backend.html#$"),
    ]),
    "tslearn": ("tslearn", "stable", [
        ("tslearn.barycenters.dtw_barycenter_averaging", _PY + "function",
         "gen_modules/barycenters/tslearn.barycenters.dtw_barycenter_averaging.html#$"),
        ("tslearn.metrics.dtw", _PY + "function",
         "gen_modules/metrics/tslearn.metrics.dtw.html#$"),
        ("tslearn.utils.to_time_series_dataset", _PY + "function",
         "gen_modules/utils/tslearn.utils.to_time_series_dataset.html#$"),
    ]),
}


def inventory_text(key):
    """The plaintext (version 2) inventory of project ``key``."""
    import sphobjinv as soi

    project, version, objects = OBJECTS[key]
    inv = soi.Inventory()
    inv.project, inv.version = project, version
    for name, kind, uri in objects:
        domain, role = kind.split(":")
        inv.objects.append(soi.DataObjStr(
            name=name, domain=domain, role=role, priority="1", uri=uri,
            dispname="-"))
    return inv.data_file(contract=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="compare the files with OBJECTS, write nothing")
    args = parser.parse_args(argv)
    import sphobjinv as soi

    stale = []
    for key in OBJECTS:
        path = HERE / f"{key}.inv"
        text = inventory_text(key)
        if args.check:
            if not path.is_file() or soi.decompress(path.read_bytes()) != text:
                stale.append(path.name)
        else:
            path.write_bytes(soi.compress(text))
            print(f"wrote {path.relative_to(HERE.parent.parent)}: "
                  f"{len(OBJECTS[key][2])} objects")
    if stale:
        print("out of date (run without --check):", ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
