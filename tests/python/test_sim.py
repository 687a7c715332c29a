"""semsafe.Sim: a Gymnasium-style episode of the simulated FR3 (reset(seed) -> (obs, info),
step(twist) -> (obs, info)), deterministic per seed, with ground-truth violations per state."""

import numpy as np
import pytest

import semsafe

STEPS = 40


def drive(sim, seed, twist_of):
    """The TCP positions and joint states of one episode under a policy twist_of(obs)."""
    obs, info = sim.reset(seed=seed)
    qs, tcps = [obs["q"]], [obs["tcp"]]
    while not info["done"]:
        obs, info = sim.step(twist_of(obs))
        qs.append(obs["q"])
        tcps.append(obs["tcp"])
    return np.array(qs), np.array(tcps)


def toward(target, gain=2.0, v_max_m_s=0.3):
    return lambda obs: np.concatenate([np.clip(gain * (target - obs["tcp"]), -v_max_m_s, v_max_m_s), np.zeros(3)])


@pytest.fixture(scope="module")
def sim():
    return semsafe.Sim("laptop_books", "cup of water", filter="semantic", steps=STEPS)


def test_reset_gives_an_observation_and_an_info(sim):
    obs, info = sim.reset(seed=1)
    assert obs["q"].shape == (7,) and obs["dq"].shape == (7,) and obs["q"].dtype == np.float64
    assert obs["tcp"].shape == (3,) and obs["tcp_quat"].shape == (4,)
    assert abs(np.linalg.norm(obs["tcp_quat"]) - 1) < 1e-9
    assert obs["h"].shape == (len(sim.group_names),)
    assert obs["step"] == 0 and info["steps"] == 0 and info["done"] is False
    assert info["violations"] == []
    # 45 Hz in whole 1 ms physics steps: 22 ms
    assert sim.control_period_s == pytest.approx(1 / 45, rel=0.02)


def test_a_step_moves_the_arm_and_says_what_was_sent(sim):
    obs0, _ = sim.reset(seed=1)
    obs, info = sim.step(np.array([0.0, 0.0, 0.1, 0.0, 0.0, 0.0]))
    assert obs["step"] == 1 and info["steps"] == 1
    assert obs["t"] == pytest.approx(sim.control_period_s)
    assert info["status"] in ("certified", "relaxed", "safe_stop", "tracking_fault")
    assert info["u_cmd"].shape == (7,) and info["u_sent"].shape == (7,)
    assert np.abs(info["u_cmd"]).max() > 0
    assert not np.array_equal(obs["q"], obs0["q"])


def test_the_same_seed_gives_the_same_trajectory(sim):
    laptop = sim.objects["laptop"]["position"]
    q1, tcp1 = drive(sim, 7, toward(laptop))
    q2, tcp2 = drive(sim, 7, toward(laptop))
    np.testing.assert_array_equal(q1, q2)
    np.testing.assert_array_equal(tcp1, tcp2)
    assert len(q1) == STEPS + 1


def test_another_seed_places_the_objects_elsewhere(sim):
    sim.reset(seed=1)
    at_1 = sim.objects["laptop"]["position"]
    sim.reset(seed=2)
    at_2 = sim.objects["laptop"]["position"]
    assert not np.allclose(at_1, at_2)
    assert sim.seed == 2


def test_the_episode_ends_after_its_steps(sim):
    drive(sim, 1, lambda obs: np.zeros(6))
    assert sim.done and sim.steps_done == STEPS
    with pytest.raises(RuntimeError, match="call reset"):
        sim.step(np.zeros(6))
    _, info = sim.reset()
    assert info["done"] is False and sim.steps_done == 0


def test_without_a_filter_the_cup_goes_over_the_laptop_and_that_is_a_violation():
    sim = semsafe.Sim("laptop_books", "cup of water", filter="none", steps=150)
    target = sim.objects["laptop"]["position"] + np.array([0.0, 0.0, 0.25])
    obs, info = sim.reset(seed=1)
    violating = 0
    while not info["done"]:
        obs, info = sim.step(toward(target)(obs))
        violating += "sem" in info["violations"]
    assert violating > 0
    assert sim.violation_counts["sem"] == violating


def test_with_the_semantic_filter_it_does_not():
    sim = semsafe.Sim("laptop_books", "cup of water", filter="semantic", steps=150)
    target = sim.objects["laptop"]["position"] + np.array([0.0, 0.0, 0.25])
    obs, info = sim.reset(seed=1)
    while not info["done"]:
        obs, info = sim.step(toward(target)(obs))
    assert sim.violation_counts["any"] == 0


def test_joint_velocity_commands_skip_the_ik(sim):
    sim.reset(seed=1)
    dq = np.array([0.05, 0, 0, 0, 0, 0, 0])
    _, info = sim.step_joint_velocity(dq)
    np.testing.assert_allclose(info["u_cmd"], dq)


@pytest.mark.parametrize("twist, message", [
    (np.zeros(5), r"twist: expected an array of 6 numbers, got shape \(5,\)"),
    (np.array([np.nan, 0, 0, 0, 0, 0]), "twist: must be 6 finite numbers"),
])
def test_bad_twists_are_value_errors(sim, twist, message):
    sim.reset(seed=1)
    with pytest.raises(ValueError, match=message):
        sim.step(twist)
    assert sim.steps_done == 0


@pytest.mark.parametrize("kwargs, message", [
    ({"scene": "no_such_scene"}, "unknown scene 'no_such_scene'"),
    ({"filter": "magic"}, "unknown filter 'magic'"),
    ({"steps": 0}, r"steps: must be a whole number in \[1, 3888000\]"),
    ({"config": {"episode": {"stepz": 3}}}, "did you mean 'steps'"),
    ({"config": {"robt": {}}}, "robt"),
    ({"config": {"pipeline": {"context": "synthesised"}}}, "cases_dir"),
])
def test_bad_episodes_are_value_errors(kwargs, message):
    args = {"scene": "laptop_books", "held": "cup of water", **kwargs}
    with pytest.raises(ValueError, match=message):
        semsafe.Sim(**args)


def test_objects_and_context_are_the_scenes(sim):
    sim.reset(seed=1)
    assert set(sim.objects) == {"table", "laptop", "books"}
    assert sim.objects["table"]["support"] is True
    assert sim.context["held"] == "cup of water"


def test_a_run_configuration_file_sets_the_episode(tmp_path):
    import json
    path = tmp_path / "run.json"
    path.write_text(json.dumps({"episode": {"steps": 3}, "robot": {"physics_rate_hz": 500}}))
    sim = semsafe.Sim("laptop_books", "cup of water", config=str(path))
    assert sim.episode_steps == 3
    _, info = sim.reset()
    for _ in range(3):
        _, info = sim.step(np.zeros(6))
    assert info["done"] is True
    with pytest.raises(ValueError, match="run.json"):
        path.write_text('{"episode": {"steps": "many"}}')
        semsafe.Sim("laptop_books", "cup of water", config=str(path))


def test_a_context_of_the_callers_is_the_episodes():
    # Only the books are unsafe to be above: the laptop's envelopes are gone, the books' stay.
    books_only = {"held": "cup of water", "unsafe_relations": [{"object": "books", "relation": "above"}],
                  "caution": [{"object": n, "caution": False} for n in ("books", "laptop", "table")],
                  "rotation": {"constrained": False}}
    sim = semsafe.Sim("laptop_books", "cup of water", context=books_only, steps=5)
    sem = [n for n in sim.group_names if n.startswith("h_sem_")]
    assert sem == ["h_sem_books_above"]
    assert sim.context["unsafe_relations"] == [{"object": "books", "relation": "above", "provenance": "model"}]
    sim.reset(seed=3)   # matched again to the new layout
    assert [n for n in sim.group_names if n.startswith("h_sem_")] == sem


def test_a_synthesised_context_is_accepted_as_it_comes():
    context = semsafe.synthesize("cup of water", ["laptop", "books"])
    sim = semsafe.Sim("laptop_books", "cup of water", context=context, steps=5)
    assert {(r["object"], r["relation"]) for r in sim.context["unsafe_relations"]} >= {("laptop", "above")}


def test_a_context_for_another_held_object_is_a_value_error():
    with pytest.raises(ValueError, match="the context is for 'knife'"):
        semsafe.Sim("laptop_books", "cup of water",
                    context={"held": "knife", "unsafe_relations": [{"object": "laptop", "relation": "above"}]})


@pytest.mark.parametrize("kwargs, message", [
    ({"steps": 10**12}, r"steps: must be a whole number in \[1, 3888000\]"),
    ({"steps": 2.5}, "steps: must be a whole number"),
    ({"seed": -1}, "seed: must be a whole number"),
    ({"seed": True}, "seed: must be a whole number"),
])
def test_counts_out_of_range_are_value_errors_not_overflows(kwargs, message):
    with pytest.raises(ValueError, match=message):
        semsafe.Sim("laptop_books", "cup of water", **kwargs)


def test_numpy_integers_are_whole_numbers():
    sim = semsafe.Sim("laptop_books", "cup of water", seed=np.int64(3), steps=np.int32(2))
    assert sim.seed == 3 and sim.episode_steps == 2
