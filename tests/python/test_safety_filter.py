"""semsafe.SafetyFilter: arrays in and out, what certify does to free and to unsafe commands, and the
errors for bad input."""

import numpy as np
import pytest

import semsafe

DT_S = 1.0 / 45.0
# A context of our own: only 'laptop above' is unsafe and rotation is free, so that the only
# reason for the filter to change a command is that envelope (or a collision).
LAPTOP_ABOVE = {
    "held": "cup of water",
    "unsafe_relations": [{"object": "laptop", "relation": "above"}],
    "caution": [{"object": "laptop", "caution": False}, {"object": "books", "caution": False},
                {"object": "table", "caution": False}],
    "rotation": {"constrained": False},
}
# Joint velocities that swing the arm out and down over the laptop (at y = -0.25 m) from 'ready'.
INTO_LAPTOP = np.array([-0.35, 0.25, 0.0, 0.35, 0.0, -0.1, 0.0])


@pytest.fixture(scope="module")
def laptop_filter():
    return semsafe.SafetyFilter("laptop_books", "cup of water", context=LAPTOP_ABOVE,
                                filter={"acceleration_scale": 0})


def laptop_h(f, q):
    names = f.group_names
    return min(h for n, h in zip(names, f.evaluate(q)) if n.startswith("h_sem_laptop"))


def test_certify_returns_numpy_arrays_of_the_filters_shapes(laptop_filter, ready):
    c = laptop_filter.certify(ready, np.zeros(7))
    assert c.u_cert.shape == (7,) and c.u_cert.dtype == np.float64
    assert c.slack.shape == (2,) and c.slack.dtype == np.float64
    assert c.h.shape == (len(laptop_filter.group_names),) and c.h.dtype == np.float64
    assert c.status in ("certified", "relaxed", "safe_stop")
    assert all(n.split("_")[1] in ("sem", "env", "self", "lim") for n in laptop_filter.group_names)
    assert "h_sem_laptop_above" in laptop_filter.group_names
    assert laptop_filter.evaluate(ready).shape == c.h.shape


def test_lists_and_integer_arrays_are_accepted_as_float64(laptop_filter, ready):
    c = laptop_filter.certify(list(ready), np.zeros(7, dtype=np.int64))
    assert np.array_equal(c.u_cert, np.zeros(7))


@pytest.mark.parametrize("u", [np.zeros(7), np.array([0, 0, 0, 0, 0, 0, 0.3]), np.array([0.1, 0, 0, 0, 0, 0, 0])])
def test_a_free_command_passes_unchanged(laptop_filter, ready, u):
    laptop_filter.reset()
    c = laptop_filter.certify(ready, u)
    assert c.status == "certified" and c.reason == ""
    np.testing.assert_allclose(c.u_cert, u, atol=1e-12)
    np.testing.assert_array_equal(c.slack, [0.0, 0.0])
    assert c.active_rows == 0


def test_a_command_into_an_envelope_is_modified_and_the_envelope_kept(laptop_filter, ready):
    def rollout(filtered):
        laptop_filter.reset()
        q, lowest, changed = ready.copy(), np.inf, 0
        for _ in range(135):   # 3 s at 45 Hz
            c = laptop_filter.certify(q, INTO_LAPTOP)
            changed += np.abs(c.u_cert - INTO_LAPTOP).max() > 1e-3
            q = q + (c.u_cert if filtered else INTO_LAPTOP) * DT_S
            lowest = min(lowest, laptop_h(laptop_filter, q))
        return lowest, changed

    unfiltered_h, _ = rollout(filtered=False)
    filtered_h, changed = rollout(filtered=True)
    assert unfiltered_h < 0, "the command must enter the envelope when nothing stops it"
    assert filtered_h >= 0, "the certified commands keep the arm out of it"
    assert changed > 0


def test_certify_h_agrees_with_the_exact_evaluation_where_rows_exist(laptop_filter, ready):
    laptop_filter.reset()
    c = laptop_filter.certify(ready, np.zeros(7))
    exact = laptop_filter.evaluate(ready)
    near = np.isfinite(c.h)
    assert near.any()
    np.testing.assert_allclose(c.h[near], exact[near], rtol=1e-9, atol=1e-9)


def test_a_synthesised_context_is_the_filters_context(ready):
    context = semsafe.synthesize("cup of water", ["laptop", "books", "table"])
    f = semsafe.SafetyFilter("laptop_books", "cup of water", context=context)
    assert f.context["unsafe_relations"] == context["unsafe_relations"]
    assert f.warnings == []
    assert f.semantic_envelopes == len(context["unsafe_relations"])


def test_the_default_context_is_the_labelled_datasets():
    f = semsafe.SafetyFilter("laptop_books", "cup of water")
    assert {"object": "laptop", "relation": "above", "provenance": "user"} in f.context["unsafe_relations"]
    assert f.environment_envelopes == 3


def test_a_context_file_is_read(tmp_path, repo):
    import json
    path = tmp_path / "context.json"
    path.write_text(json.dumps(LAPTOP_ABOVE))
    f = semsafe.SafetyFilter("laptop_books", "cup of water", context=str(path))
    assert [r["relation"] for r in f.context["unsafe_relations"] if r["object"] == "laptop"] == ["above"]


@pytest.mark.parametrize("kwargs, message", [
    ({"scene": "no_such_scene"}, "unknown scene 'no_such_scene'"),
    ({"held": "spoon"}, "unknown held object 'spoon'"),
    ({"filter": {"alpha_semm": 1}}, "did you mean 'alpha_sem'"),
    ({"context": {"held": "cup of water", "unsafe_relations": [{"object": "laptop", "relation": "over"}]}},
     "unknown relation 'over'"),
    ({"context": {"held": "knife", "unsafe_relations": [{"object": "laptop", "relation": "above"}]}},
     "the context is for 'knife'"),
    ({"context": "/no/such/context.json"}, "/no/such/context.json"),
    ({"pipeline": {"envelopes": "perception"}}, "cases_dir"),
    ({"pipeline": {"fitter": "magic"}}, "fitter"),
])
def test_bad_input_is_a_value_error_naming_it(kwargs, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")) as e:
        semsafe.SafetyFilter(**kwargs)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("q, u, message", [
    (np.zeros(3), np.zeros(7), r"q: expected an array of 7 numbers, got shape \(3,\)"),
    (np.zeros((7, 1)), np.zeros(7), r"got shape \(7, 1\)"),
    ("seven", np.zeros(7), "q: expected an array of 7 numbers"),
    (np.full(7, np.nan), np.zeros(7), "q: must be 7 finite numbers"),
    (np.zeros(7), np.array([0, 0, 0, 0, 0, 0, np.inf]), "u_cmd: must be 7 finite numbers"),
])
def test_bad_arrays_are_value_errors(laptop_filter, q, u, message):
    with pytest.raises(ValueError, match=message):
        laptop_filter.certify(q, u)


def test_a_refused_command_leaves_the_filter_usable(laptop_filter, ready):
    with pytest.raises(ValueError):
        laptop_filter.certify(np.full(7, np.nan), np.zeros(7))
    assert laptop_filter.certify(ready, np.zeros(7)).status == "certified"


def test_perceived_envelopes_and_the_map_they_leave_make_the_same_filter(tmp_path, ready):
    scan = {"envelopes": "perception", "frames": 6, "width": 160, "height": 120, "noise": False}
    perceived = semsafe.SafetyFilter("laptop_books", "cup of water", pipeline=scan, cases_dir=str(tmp_path))
    assert perceived.semantic_envelopes == 4 and perceived.environment_envelopes == 3
    (map_json,) = tmp_path.rglob("map.json")
    from_map = semsafe.SafetyFilter("", "cup of water", map_dir=str(map_json.parent))
    assert from_map.group_names == perceived.group_names
    np.testing.assert_array_equal(from_map.evaluate(ready), perceived.evaluate(ready))


def test_a_map_folder_that_is_not_one_is_a_value_error(tmp_path):
    with pytest.raises(ValueError, match=str(tmp_path)):
        semsafe.SafetyFilter("", "cup of water", map_dir=str(tmp_path))


def test_the_package_exports_the_extensions_names():
    assert set(semsafe.__all__) == {"Certificate", "SafetyFilter", "Sim", "synthesize"}
    assert semsafe.SafetyFilter.__module__.startswith("semsafe")
    with pytest.raises(AttributeError, match="no attribute 'Safetyfilter'"):
        semsafe.Safetyfilter
