"""compare's one registry module: lookup by name, class or instance.

compare's registries (``compare.scores.SCORES``, ``compare.detect.DETECTORS``) are
name -> class tables; :func:`resolve` builds a configured score or detector from a
name, a class or an instance (their numeric parameters are checked by
:mod:`compare._checks`). The names a scene may refer to, across the packages, are
:func:`compare.scene.names`: it reads the registries, which import this module, so it
lives with the scene (a lookup here would make the two import each other).
"""

from __future__ import annotations

import dataclasses
import difflib

__all__ = ["resolve"]


def resolve(family: str, spec, registry: dict, base: type, /, **params):
    """A configured object of ``registry`` from a name, a class or an instance.

    Raises
    ------
    ValueError
        Unknown name (the message lists the names and suggests the closest).
    TypeError
        Parameters given with an instance, or a parameter the class does not have.

    The four arguments are positional-only: a parameter of the class may share a name
    with one of them (``onset``'s ``base``) and reaches the class in ``params``.
    """
    if isinstance(spec, base):
        if params:
            raise TypeError(f"parameters {sorted(params)} given with a configured "
                            f"{spec.name!r} {family}; pass it by name instead")
        return spec
    if isinstance(spec, type) and issubclass(spec, base) and spec.name:
        cls = spec
    elif isinstance(spec, str) and spec in registry:
        cls = registry[spec]
    else:
        near = difflib.get_close_matches(str(spec), list(registry), n=1, cutoff=0.4)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise ValueError(f"`{family}` must be one of {tuple(registry)}, got {spec!r}{hint}")
    allowed = sorted(f.name for f in dataclasses.fields(cls))  # not the ClassVars
    unknown = sorted(set(params) - set(allowed))
    if unknown:
        raise TypeError(f"{family} {cls.name!r} has no parameter(s) {unknown}; allowed: "
                        f"{allowed}")
    return cls(**params)
