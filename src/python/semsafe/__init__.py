"""semsafe: the semantic CBF safety filter for the Franka Research 3, from Python.

    SafetyFilter(scene, held, context=..., filter=...)   certify(q, u_cmd) -> Certificate
    synthesize(held, labels, backend=...)                the semantic context, as `semsafe synth`
    Sim(scene, held, filter="semantic")                  reset(seed) / step(twist) -> (obs, info)

Arrays are numpy float64; joint values in rad and rad/s, positions in m, world frame (the robot
base). Bad input raises ValueError with the project's one-line message (naming the file, field or
argument); other failures raise RuntimeError. certify and step release the GIL.
"""

from ._semsafe import Certificate, SafetyFilter, Sim, synthesize

__all__ = ["Certificate", "SafetyFilter", "Sim", "synthesize"]
