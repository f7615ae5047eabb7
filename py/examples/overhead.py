"""Per-call overhead of the bindings: timeit median (ns) of one call, and per element of a vectorised call.

    py/.venv/bin/python py/examples/overhead.py

Prints one line per case. A Python baseline (a no-op Python function call, and numpy's own
`np.add` on (4,) arrays) is printed for scale.
"""

import statistics
import timeit

import numpy as np

import adcs


def median_ns(stmt, number, repeat=7, **ns):
    t = timeit.repeat(stmt, number=number, repeat=repeat, globals=ns)
    return statistics.median(t) / number * 1e9


def main():
    q = adcs.quat.elementary_z(0.3)
    p = adcs.quat.elementary_x(0.2)
    w = np.array([0.01, -0.02, 0.03])
    wl = [0.01, -0.02, 0.03]
    prop = adcs.AttitudePropagator(0.1)
    prop32 = adcs.AttitudePropagator(0.1, precision="f32")
    n = 100_000
    rng = np.random.default_rng(1)
    qs = rng.normal(size=(n, 4))
    qs /= np.linalg.norm(qs, axis=1, keepdims=True)
    ps = rng.normal(size=(n, 4))
    vs = rng.normal(size=(n, 3))
    omegas = rng.normal(scale=0.01, size=(n, 3))

    def noop(a, b):
        return a

    bdot = adcs.Bdot(1e-4, [0.2, 0.2, 0.2], 1e-7, 1.0)
    bdot32 = adcs.Bdot(1e-4, [0.2, 0.2, 0.2], 1e-7, 1.0, precision="f32")
    b = np.array([2e-5, -1e-5, 3e-5])
    env = dict(
        adcs=adcs, q=q, p=p, w=w, wl=wl, prop=prop, prop32=prop32, noop=noop, np=np,
        bdot=bdot, bdot32=bdot32, b=b,
    )
    single = [
        ("python no-op call noop(q, p)", "noop(q, p)"),
        ("numpy np.add(q, p) on (4,)", "np.add(q, p)"),
        ("quat.multiply(q, p)", "adcs.quat.multiply(q, p)"),
        ("quat.rotate(q, w)", "adcs.quat.rotate(q, w)"),
        ("quat.phi(q, p) -> float", "adcs.quat.phi(q, p)"),
        ("quat.multiply(list, list)", "adcs.quat.multiply([1.0, 0, 0, 0], [0.0, 1, 0, 0])"),
        ("AttitudePropagator.step(ndarray) f64", "prop.step(w)"),
        ("AttitudePropagator.step(list) f64", "prop.step(wl)"),
        ("AttitudePropagator.step(ndarray) f32", "prop32.step(w)"),
        ("Bdot.step(ndarray) f64 -> DipoleCommand", "bdot.step(b)"),
        ("Bdot.step(ndarray) f32 -> DipoleCommand", "bdot32.step(b)"),
    ]
    print(f"{'case':48s} {'ns/call':>10s}")
    for label, stmt in single:
        print(f"{label:48s} {median_ns(stmt, 20_000, **env):10.0f}")

    envb = dict(adcs=adcs, qs=qs, ps=ps, vs=vs, omegas=omegas, q=q)
    batch = [
        ("quat.multiply (N,4)x(N,4)", "adcs.quat.multiply(qs, ps)"),
        ("quat.rotate (N,4),(N,3)", "adcs.quat.rotate(qs, vs)"),
        ("quat.phi (N,4),(N,4)", "adcs.quat.phi(qs, ps)"),
        ("dcm.from_quat (N,4)", "adcs.dcm.from_quat(qs)"),
        ("propagate.integrate q0,(N,3)", "adcs.propagate.integrate(q, omegas, 0.1)"),
    ]
    print(f"\nN = {n}")
    print(f"{'case':48s} {'ns/element':>10s}")
    for label, stmt in batch:
        print(f"{label:48s} {median_ns(stmt, 5, **envb) / n:10.1f}")


if __name__ == "__main__":
    main()
