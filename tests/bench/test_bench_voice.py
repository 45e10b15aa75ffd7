"""``skysim bench voice``: the voice sets, and the held-out paper line the issue's bar reads."""

from __future__ import annotations

import json

import pytest

from skysim.bench.voice import COMMANDS, HELD_OUT, SEEN, TUNED, main, parse_voices


def test_the_voice_sets_do_not_overlap():
    assert not set(TUNED) & set(SEEN) and not set(TUNED) & set(HELD_OUT)
    assert not set(SEEN) & set(HELD_OUT) and len(set(HELD_OUT)) == 8
    assert sum(category == "paper" for category, _, _ in COMMANDS) == 13


def test_bad_voices_are_a_clear_error():
    from skysim.errors import InvalidInput

    with pytest.raises(InvalidInput, match="VOICE@WPM"):
        parse_voices("en-us@5000")


def test_a_held_out_voice_gets_its_paper_line(tmp_path, capsys):
    out = tmp_path / "voice.json"
    assert main(["--voices", HELD_OUT[0], "--noise", "clean", "--json", str(out)]) == 0
    table = capsys.readouterr().out
    report = json.loads(out.read_text())
    assert report["held_out_paper"]["total"] == 13
    assert report["held_out"]["total"] == len(COMMANDS)
    assert {row["category"] for row in report["rows"]} == {"paper", "paraphrase"}
    assert "held out, paper" in table and HELD_OUT[0].split("@")[0] in table
    # the line's accuracy is the paper rows' share flown right
    paper = [row for row in report["rows"] if row["category"] == "paper"]
    assert report["held_out_paper"]["accuracy"] == pytest.approx(
        sum(row["correct"] for row in paper) / 13, abs=1e-4)
