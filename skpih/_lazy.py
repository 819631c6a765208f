"""Attributes of a package imported on first use (private; PEP 562)."""

import importlib


def lazy_attributes(package, names, modules=()):
    """``(__getattr__, __dir__)`` for the package named ``package``.

    ``names`` maps each public name to the module (relative to the package)
    that defines it; ``modules`` are submodules reachable as attributes.
    A name is imported on first access and kept in the package's namespace.
    """
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name):
        if name in names:
            module = importlib.import_module(f".{names[name]}", package)
            value = getattr(module, name)
        elif name in modules:
            value = importlib.import_module(f".{name}", package)
        else:
            raise AttributeError(
                f"module {package!r} has no attribute {name!r}")
        namespace[name] = value
        return value

    def __dir__():
        return sorted(set(namespace) | set(names) | set(modules))

    return __getattr__, __dir__
