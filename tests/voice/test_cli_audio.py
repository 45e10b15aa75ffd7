"""``skysim plan|run --audio`` and ``skysim listen``: transcribe, show, refuse or fly."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import types

import numpy as np
import pytest
from voice_support import wav_of
from whisper_wire import WhisperServer

from skysim.cli import main
from skysim.config import Config
from skysim.voice.judge import plan_goals, same_goals
from skysim.voice.synth import speak


@pytest.fixture()
def sphere_wav(tmp_path, speech):
    path = tmp_path / "sphere.wav"
    path.write_bytes(speech)
    return path


def test_plan_audio_json_flies_the_typed_plan(sphere_wav):
    done = subprocess.run([sys.executable, "-m", "skysim", "plan", "--audio", str(sphere_wav),
                           "--drones", "10", "--json"], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["transcript"] == "form a sphere of radius two meters"
    assert 0.5 <= out["confidence"] <= 1.0
    assert out["transcriber"] == "pocketsphinx"
    assert 'heard: "form a sphere of radius two meters"' in done.stderr
    typed = plan_goals("Form a sphere of radius 2 meters.", 10, Config())
    assert same_goals(np.asarray(out["goals"]), typed)


def _bad_files(tmp_path):
    files = {"empty": b"", "not-wav": b"<html>not audio</html>",
             "ten-minutes": wav_of(np.full(600 * 8000, 3000, np.int16), 8000),
             "silence": wav_of(np.zeros(32000, np.int16), 16000)}
    for name, data in files.items():
        (tmp_path / f"{name}.wav").write_bytes(data)
    return {name: tmp_path / f"{name}.wav" for name in files}


@pytest.mark.parametrize(("name", "reason"), [
    ("empty", "audio is empty"), ("not-wav", "audio is not a WAV file"),
    ("ten-minutes", "audio is too long: 600.0 s > 30 s"), ("silence", "audio is silent")])
def test_bad_audio_is_one_line_exit_2_and_nothing_flown(tmp_path, capsys, name, reason):
    path = _bad_files(tmp_path)[name]
    out = tmp_path / "run"
    assert main(["plan", "--audio", str(path), "--drones", "4", "--json"]) == 2
    assert main(["run", "--audio", str(path), "--drones", "4", "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 2 and all(line.startswith("skysim: error: " + reason)
                                   for line in lines)
    assert not out.exists()


def test_doubtful_transcript_is_not_flown_and_suggests(tmp_path, sphere_wav, capsys):
    config = tmp_path / "strict.toml"
    config.write_text("[voice]\nmin_confidence = 0.999\n")
    out = tmp_path / "run"
    assert main(["run", "--audio", str(sphere_wav), "--config", str(config), "--out",
                 str(out), "--drones", "10"]) == 3
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith('skysim: error: heard "form a sphere of radius two meters" with '
                          "confidence 0.")
    assert err.endswith('not flown; did you mean: "form a sphere of radius two meters"?')
    assert not out.exists()


def test_a_doubtful_negated_command_is_not_offered_without_its_negation(tmp_path, capsys):
    spoken = tmp_path / "dont.wav"
    spoken.write_bytes(speak("don't land", "en-us", 160))
    config = tmp_path / "strict.toml"
    config.write_text("[voice]\nmin_confidence = 0.999\n")
    assert main(["plan", "--audio", str(spoken), "--config", str(config),
                 "--drones", "4"]) == 3
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith('skysim: error: heard "don')
    assert err.endswith("not flown; speak again") and "did you mean" not in err


def test_audio_and_text_together_is_usage_error(sphere_wav, capsys):
    assert main(["plan", "land", "--audio", str(sphere_wav)]) == 2
    assert "either TEXT or --audio" in capsys.readouterr().err


def test_unknown_transcriber_lists_valid(sphere_wav, capsys):
    assert main(["plan", "--audio", str(sphere_wav), "--transcriber", "siri"]) == 2
    err = capsys.readouterr().err
    assert "unknown transcriber 'siri'; valid: openai, pocketsphinx, whisper" in err


def test_openai_transcriber_from_the_command_line(tmp_path, sphere_wav, capsys):
    server = WhisperServer().start()
    try:
        server.script("Form a circle of radius 2 m at 2 m height.")
        config = tmp_path / "whisper.toml"
        config.write_text(f'[voice]\nbase_url = "{server.url}"\nmodel = "small.en"\n')
        assert main(["plan", "--audio", str(sphere_wav), "--transcriber", "openai",
                     "--config", str(config), "--drones", "8", "--json"]) == 0
    finally:
        server.stop()
    out = json.loads(capsys.readouterr().out)
    assert out["transcript"] == "form a circle of radius 2 m at 2 m height"
    assert out["transcriber"] == "openai"
    assert same_goals(np.asarray(out["goals"]),
                      plan_goals("form a circle of radius 2 m at 2 m height", 8, Config()))


def test_listen_without_sounddevice_says_how_to_install(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "sounddevice", None)
    assert main(["listen", "--drones", "3"]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "pip install sounddevice" in err


class _FakeMicrophone(types.SimpleNamespace):
    """A sounddevice stand-in whose InputStream plays ``wav`` into the callback."""

    def __init__(self, samples: np.ndarray) -> None:
        super().__init__()
        self.samples = samples

    def InputStream(self, samplerate, channels, dtype, callback):  # noqa: N802
        samples = self.samples

        class Stream:
            def __enter__(self):
                for start in range(0, len(samples), 1600):
                    block = samples[start:start + 1600, None].astype(np.float32)
                    callback(block, len(block), None, None)
                return self

            def __exit__(self, *exc):
                return False

        assert (samplerate, channels, dtype) == (16000, 1, "float32")
        return Stream()


@pytest.mark.parametrize("answer", ["y", "n"])
def test_listen_asks_before_flying(tmp_path, monkeypatch, capsys, speech, answer):
    from skysim.voice import decode_wav

    audio, _ = decode_wav(speech)
    monkeypatch.setitem(sys.modules, "sounddevice", _FakeMicrophone(audio))
    answers = iter(["", "", answer])
    asked: list[str] = []

    def ask(prompt: str) -> str:
        asked.append(prompt)
        return next(answers)

    monkeypatch.setattr("builtins.input", ask)
    out = tmp_path / "run"
    code = main(["listen", "--drones", "10", "--out", str(out), "--no-plots"])
    assert asked[-1] == 'fly "form a sphere of radius two meters"? [y/N] '
    if answer == "y":
        assert code == 0 and (out / "metrics.json").is_file()
    else:
        assert code == 3 and not out.exists()
        assert "not confirmed: nothing is flown" in capsys.readouterr().err
    assert threading.active_count() < 20
