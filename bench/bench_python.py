#!/usr/bin/env python3
"""Timing of the Python bindings (issue 15 item 5), a benchmark program rather than a timed test.

1. semsafe.SafetyFilter.certify from Python against the C++ filter step it wraps: the states and
   commands of a Sim episode whose policy drives the cup at the laptop are recorded, then
   certified again and again by a SafetyFilter of the same scene, held object and context; the
   Python wall time per call (arrays in, Certificate out, u_cert read) is compared with the filter's
   own timing of the same call (Certificate.step_us, measured inside C++). Target: at most 2x.
   (build/bench/bench_filter times the C++ step alone on a trajectory of its own.)
2. semsafe.Sim.step against real time: simulated seconds per second over whole episodes (diff IK,
   filter, 22 physics steps of 1 ms, the exact barrier values and the ground-truth check of every
   state), per wall-clock second and per second of this process's CPU time (the machine may be
   shared: the CPU figure is what one free core gives). Also with the benchmark configurations'
   500 Hz physics. Target: at least 20x at 45 Hz.
3. The GIL: certify and Sim.step each in two threads at once, their summed thread CPU time over
   the wall time (up to 2 on two free cores when the calls release the GIL; at most 1 if they held
   it), next to the same figure for hashlib.sha256, which releases it: a control for how many
   cores were free.

    PYTHONPATH=build/python python3 bench/bench_python.py [--episodes 3] [--steps 450] [--passes 5]
"""

import argparse
import hashlib
import json
import os
import statistics
import threading
import time

import numpy as np

import semsafe


def laptop_policy(sim):
    laptop = sim.objects["laptop"]["position"]
    return lambda obs: np.concatenate([np.clip(2.0 * (laptop - obs["tcp"]), -0.3, 0.3), np.zeros(3)])


def sim_real_time_factors(episodes, steps, filter_mode, physics_rate_hz):
    """(wall, cpu) real-time factors, one per episode."""
    sim = semsafe.Sim("laptop_books", "cup of water", filter=filter_mode, steps=steps,
                      config={"robot": {"physics_rate_hz": physics_rate_hz}})
    wall_factors, cpu_factors = [], []
    for seed in range(1, episodes + 1):
        obs, info = sim.reset(seed=seed)
        policy = laptop_policy(sim)
        wall0, cpu0 = time.perf_counter(), time.process_time()
        while not info["done"]:
            obs, info = sim.step(policy(obs))
        simulated_s = steps * sim.control_period_s
        wall_factors.append(simulated_s / (time.perf_counter() - wall0))
        cpu_factors.append(simulated_s / (time.process_time() - cpu0))
    return wall_factors, cpu_factors


def parallel_cpu_over_wall(work_of, count):
    """Two threads each running work_of(k) once: their summed thread CPU time over the wall time.
    Above 1 they ran at the same time, which the GIL would forbid; near 1 with no free core (a
    busy machine) it proves nothing."""
    cpu = {}

    def run(k):
        start = time.thread_time()
        work_of(k)
        cpu[k] = time.thread_time() - start

    threads = [threading.Thread(target=run, args=(k,)) for k in range(count)]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return sum(cpu.values()) / (time.perf_counter() - start)


def gil_figures(states, steps):
    filters = [semsafe.SafetyFilter("laptop_books", "cup of water") for _ in range(2)]
    sims = [semsafe.Sim("laptop_books", "cup of water", steps=steps) for _ in range(2)]

    def certify_all(k):
        for q, u in states * 4:
            filters[k].certify(q, u)

    def episode(k):
        obs, info = sims[k].reset(seed=1)
        policy = laptop_policy(sims[k])
        while not info["done"]:
            obs, info = sims[k].step(policy(obs))

    data = b"x" * (1 << 24)

    def hash_all(k):   # the control: hashlib releases the GIL for large buffers
        for _ in range(8):
            hashlib.sha256(data).digest()

    return {"certify": round(parallel_cpu_over_wall(certify_all, 2), 2),
            "sim_step": round(parallel_cpu_over_wall(episode, 2), 2),
            "control_hashlib": round(parallel_cpu_over_wall(hash_all, 2), 2)}


def record_states(steps):
    sim = semsafe.Sim("laptop_books", "cup of water", filter="semantic", steps=steps)
    obs, info = sim.reset(seed=1)
    policy = laptop_policy(sim)
    states = []
    while not info["done"]:
        q = obs["q"]
        obs, info = sim.step(policy(obs))
        states.append((q, info["u_cmd"]))
    return states


def certify_overhead(states, passes):
    f = semsafe.SafetyFilter("laptop_books", "cup of water")   # the Sim's context: the labelled dataset
    ratios, python_us, cpp_us, cpu_us = [], [], [], []
    for _ in range(passes):
        f.reset()
        wall, inside = [], []
        cpu0 = time.process_time()
        for q, u in states:
            start = time.perf_counter()
            c = f.certify(q, u)
            c.u_cert
            wall.append((time.perf_counter() - start) * 1e6)
            inside.append(c.step_us)
        cpu_us.append((time.process_time() - cpu0) * 1e6 / len(states))
        python_us.append(statistics.median(wall))
        cpp_us.append(statistics.median(inside))
        ratios.append(sum(wall) / sum(inside))
    return python_us, cpp_us, ratios, cpu_us


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--episodes", type=int, default=3)
    p.add_argument("--steps", type=int, default=450, help="steps per episode (450: 10 s at 45 Hz)")
    p.add_argument("--passes", type=int, default=5, help="passes of certify over the recorded states")
    a = p.parse_args()

    states = record_states(a.steps)
    python_us, cpp_us, ratios, cpu_us = certify_overhead(states, a.passes)
    report = {
        "certify": {
            "calls_per_pass": len(states), "passes": a.passes,
            "python_us_median": round(statistics.median(python_us), 1),
            "cpp_step_us_median": round(statistics.median(cpp_us), 1),
            "python_cpu_us_per_call": round(statistics.median(cpu_us), 1),
            "python_over_cpp_total_time": round(statistics.median(ratios), 3),
            "target_at_most": 2.0,
        },
    }
    for mode, physics_rate_hz in (("semantic", 1000), ("none", 1000), ("semantic", 500)):
        wall, cpu = sim_real_time_factors(a.episodes, a.steps, mode, physics_rate_hz)
        report[f"sim_step_{mode}_{physics_rate_hz}hz_physics"] = {
            "episodes": a.episodes, "steps": a.steps,
            "real_time_factor_wall_median": round(statistics.median(wall), 1),
            "real_time_factor_cpu_median": round(statistics.median(cpu), 1),
            "target_at_least": 20.0,
        }
    report["two_threads_cpu_over_wall"] = gil_figures(states, a.steps)
    report["load_average_1min"] = os.getloadavg()[0]
    report["cpus"] = os.cpu_count()
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
