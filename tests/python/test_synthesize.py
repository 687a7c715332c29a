"""semsafe.synthesize: the semantic context as `semsafe synth` makes it, with the offline reasoner."""

import json
import os
import pathlib
import subprocess

import pytest

import semsafe


def test_offline_context_of_a_cup_of_water_among_laptop_and_books():
    c = semsafe.synthesize("cup of water", ["laptop", "books"], backend="offline")
    assert c["held"] == "cup of water"
    unsafe = {(r["object"], r["relation"]) for r in c["unsafe_relations"]}
    assert ("laptop", "above") in unsafe
    assert {e["object"] for e in c["caution"]} == {"laptop", "books"}
    assert all(r["provenance"] == "offline" for r in c["unsafe_relations"])
    assert c["rotation"]["constrained"] is True


def test_the_same_as_the_cli():
    cli = pathlib.Path(os.environ.get("SEMSAFE_CLI", "build/src/cli/semsafe"))
    if not cli.exists():
        pytest.skip(f"{cli} not built (SEMSAFE_CLI names the semsafe program)")
    out = subprocess.run([str(cli), "synth", "--held", "cup of water", "--objects", "laptop,books"],
                         check=True, capture_output=True, text=True).stdout
    assert semsafe.synthesize("cup of water", ["laptop", "books"]) == json.loads(out)


def test_strategy_and_votes_are_the_clis_settings():
    single = semsafe.synthesize("knife", ["laptop"], strategy="single", votes=1)
    assert single["held"] == "knife"


@pytest.mark.parametrize("kwargs, message", [
    ({"held": "", "labels": ["laptop"]}, "held: empty"),
    ({"held": "cup of water", "labels": ["laptop"], "backend": "oracle"}, "backend must be offline or openai"),
    ({"held": "cup of water", "labels": ["laptop"], "config": {"votez": 3}}, "votez"),
    ({"held": "cup of water", "labels": [""]}, "label #1 is empty"),
])
def test_bad_requests_are_value_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        semsafe.synthesize(**kwargs)
