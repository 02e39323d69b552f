"""Lazy package attributes (PEP 562): a package's names load their module on first use.

A package that lists its public names here imports nothing heavy until one is used, so
that reading a constant (the design bounds, say) does not load SciPy, CasADi or
OpenMDAO: ``uas-codesign --help`` answers at once.
"""

import importlib
import sys
import types


class _LazyPackage(types.ModuleType):
    """A package whose exported names win over its submodules of the same name.

    Importing submodule ``pkg.precheck`` makes the import system set attribute
    ``precheck`` of ``pkg`` to the module; when ``precheck`` is an exported function of
    that module, the function is what ``from pkg import precheck`` must give.
    """

    def __setattr__(self, name, value):
        exports = self.__dict__.get("_EXPORTS", {})
        if (isinstance(value, types.ModuleType) and name in exports
                and value.__name__ == f"{self.__name__}.{name}"):
            return  # the exported object, not its module, is bound on first use
        super().__setattr__(name, value)


def lazy_exports(package, exports):
    """``__getattr__`` and ``__dir__`` for ``package`` (its ``__name__``).

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : dict
        Public name -> the submodule (relative to ``package``) that defines it.

    Returns
    -------
    (callable, callable)
        The module's ``__getattr__`` and ``__dir__``.
    """
    module = sys.modules[package]
    module._EXPORTS = exports
    module.__class__ = _LazyPackage

    def __getattr__(name):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f".{exports[name]}", package), name)
        module.__dict__[name] = value  # the next lookup is a plain attribute
        return value

    def __dir__():
        return sorted(set(vars(module)) | set(exports))

    return __getattr__, __dir__
