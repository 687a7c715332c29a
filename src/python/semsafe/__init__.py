"""semsafe: the semantic CBF safety filter for the Franka Research 3, from Python.

    SafetyFilter(scene, held, context=..., filter=...)   certify(q, u_cmd) -> Certificate
    synthesize(held, labels, backend=...)                the semantic context, as `semsafe synth`
    Sim(scene, held, filter="semantic")                  reset(seed) / step(twist) -> (obs, info)
    semsafe.stream.StreamClient                          the client of `semsafe run --operator stream`

Arrays are numpy float64; joint values in rad and rad/s, positions in m, world frame (the robot
base). Bad input raises ValueError with the project's one-line message (naming the file, field or
argument); other failures raise RuntimeError. certify and step release the GIL.

The first four come from the compiled extension _semsafe, which the build puts next to this file
in build/python/semsafe (PYTHONPATH=build/python). They are loaded when first used, so that the
pure-Python semsafe.stream also imports from the source tree, where no extension is built.
"""

_EXTENSION_NAMES = ("Certificate", "SafetyFilter", "Sim", "synthesize")

__all__ = list(_EXTENSION_NAMES)


def __getattr__(name):
    if name not in _EXTENSION_NAMES:
        raise AttributeError(f"module 'semsafe' has no attribute {name!r}")
    try:
        from . import _semsafe
    except ImportError as e:
        raise ImportError(f"semsafe.{name} needs the compiled extension semsafe._semsafe, which is not "
                          f"next to {__file__} (build the project and import semsafe from build/python): {e}") from e
    return getattr(_semsafe, name)


def __dir__():
    return sorted(list(globals()) + list(_EXTENSION_NAMES))
