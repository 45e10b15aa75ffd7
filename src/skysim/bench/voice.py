"""Voice benchmark: the paper's commands and paraphrases spoken by espeak-ng voices at several
speeds, with and without white noise, transcribed and planned as ``skysim plan --audio``
does, judged against the typed command's plan geometrically.

Per voice x speed x noise: word error rate, command accuracy (flown and the same goals as
the typed command, within 5 cm), wrongly flown (flown, different goals: the unsafe case),
and transcription latency. ``skysim bench voice [--voices V@WPM,..] [--noise clean,20]
[--transcriber NAME] [--json [PATH]] [--failures]``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence
from typing import Any

from skysim.bench.output import add_json_option, emit_report, progress
from skysim.cli.voice import add_transcriber_options, voice_config
from skysim.config import Config
from skysim.errors import InvalidInput
from skysim.voice import cached_transcriber, decode_wav
from skysim.voice.judge import plan_goals, same_goals, word_error_rate
from skysim.voice.spoken import for_planner, spell_out
from skysim.voice.synth import add_noise, speak

COMMANDS: tuple[tuple[str, str, int], ...] = (
    # (category, typed command, drones): the paper's commands ...
    ("paper", "Form a circle around the center at a 2m height.", 10),
    ("paper", "Form a triangle around the center.", 3),
    ("paper", "Form a circle with a radius of 2 meters.", 10),
    ("paper", "Form a sphere of radius 2 meters.", 10),
    ("paper", "Form a 5x6 grid at a height of 2 meters.", 30),
    ("paper", "Form a 3D cube.", 8),
    ("paper", "Form a christmas tree.", 10),
    ("paper", "Form a triangle at height 2m centered at zero.", 3),
    ("paper", "Form a circle of radius 3m at height 2m centered at zero.", 10),
    ("paper", "Form a 5x6 grid pattern at height 2m.", 30),
    ("paper", "All drones swap positions with the drone directly opposite to you.", 10),
    ("paper", "Form a star.", 10),
    ("paper", "All drones converge on one point.", 10),
    # ... and paraphrases of them and of everyday moves.
    ("paraphrase", "make a circle with radius 2 meters at a height of 2 meters", 10),
    ("paraphrase", "please form a sphere with a radius of 2 meters", 10),
    ("paraphrase", "arrange into a 5 by 6 grid at 2 meters height", 30),
    ("paraphrase", "form a hexagon of radius 3 meters", 6),
    ("paraphrase", "move 2 meters forward", 10),
    ("paraphrase", "rotate 90 degrees clockwise", 10),
    ("paraphrase", "climb 1.5 meters", 10),
    ("paraphrase", "land", 10),
)
TUNED = ("en-us@160", "en-gb@175", "en-us+f2@165", "en-gb-x-rp@150")
"""Voices the pocketsphinx settings (noise floor, discount, language weight, confidence
threshold) were chosen on."""
SEEN = ("en-us+f3@140", "en-gb-scotland@190", "en-029@150", "en-us+m3@180",
        "en-gb-x-gbclan@165", "en-gb-x-gbcwmd@155", "en-us-nyc@175", "en-us+f4@150")
"""Voices pocketsphinx was not tuned on, but whose failures Whisper base's prompt, the
planner-in-the-loop rules, the repair by sound and the ambiguity weight were chosen
looking at (the last four were held out until the repair was measured on them)."""
HELD_OUT_1 = ("en-gb-x-rp+m5@170", "en-gb-scotland+f4@160", "en-us-nyc+m7@150",
              "en-029+f2@175")
"""Voices and speeds nothing was tuned on or looked at (picked before any of them was
transcribed); measured after each step of the repair release, only their tables read."""
HELD_OUT_2 = ("en-us+m1@165", "en-gb+f5@155", "en-gb-x-gbclan+m4@175", "en-gb-x-gbcwmd+f1@160")
"""Four more, picked before the second-opinion release was measured and first transcribed
by its final setting."""
HELD_OUT = (*HELD_OUT_1, *HELD_OUT_2)
"""The issue's acceptance is measured on these."""
NOISE = (None, 20.0)
"""Signal-to-noise ratios, dB (None: clean)."""


def parse_voices(text: str) -> list[tuple[str, int]]:
    """``"en-us@160,en-gb@175"`` -> [(voice, words a minute)], speeds 80..450."""
    out = []
    for part in filter(None, (p.strip() for p in text.split(","))):
        voice, _, wpm = part.partition("@")
        if not voice or not wpm.isdigit() or not 80 <= int(wpm) <= 450:
            raise InvalidInput(f"--voices wants VOICE@WPM with 80 <= WPM <= 450, got {part!r}")
        out.append((voice, int(wpm)))
    if not out:
        raise InvalidInput("--voices needs at least one VOICE@WPM")
    return out


def run_one(typed: str, drones: int, voice: str, wpm: int, snr: float | None,
            config: Config) -> dict[str, Any]:
    """Speak ``typed`` (spelled out), transcribe and plan it: one result row."""
    spoken = spell_out(typed) or typed.lower()
    audio, rate = decode_wav(add_noise(speak(spoken, voice, wpm), snr), config.voice.max_seconds)
    began, cpu = time.perf_counter(), time.process_time()
    heard = cached_transcriber(config).transcribe(audio, rate)
    latency, cpu = time.perf_counter() - began, time.process_time() - cpu
    sure = heard.confidence >= config.voice.min_confidence
    goals = plan_goals(for_planner(heard.text), drones, config)
    want = plan_goals(typed, drones, config)
    if want is None:
        raise InvalidInput(f"benchmark command {typed!r} does not plan for {drones} drones")
    planned = goals is not None
    right = planned and same_goals(goals, want)
    flown = sure and planned
    return {"command": typed, "spoken": spoken, "voice": voice, "wpm": wpm,
            "snr_db": snr, "transcript": heard.text, "confidence": round(heard.confidence, 4),
            "wer": round(word_error_rate(spoken, heard.text), 4), "planned": planned,
            "plan_right": right, "flown": flown, "correct": flown and right,
            "wrong_flown": flown and not right,
            "duration_s": round(heard.duration_s, 3), "latency_s": round(latency, 4),
            "cpu_s": round(cpu, 4)}


def summarise(rows: Sequence[dict[str, Any]], held_out: Sequence[str]) -> dict[str, Any]:
    """Per (voice, wpm, snr) group and overall: mean WER, accuracy, wrongly flown, latency."""
    groups: dict[tuple[str, int, Any], list[dict[str, Any]]] = {}
    for row in rows:
        groups.setdefault((row["voice"], row["wpm"], row["snr_db"]), []).append(row)
    results = [{"voice": v, "wpm": w, "snr_db": s, "held_out": f"{v}@{w}" in held_out,
                **_stats(g)} for (v, w, s), g in groups.items()]
    held = [r for r in rows if f"{r['voice']}@{r['wpm']}" in held_out]
    paper = [r for r in held if r.get("category") == "paper"]
    return {"results": results, "rows": list(rows), "overall": _stats(rows),
            "held_out": _stats(held) if held else None,
            "held_out_paper": _stats(paper) if paper else None}


def _stats(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    n = len(rows)
    long = [r for r in rows if r["duration_s"] >= 2.0] or list(rows)
    latency_4s = sorted(4.0 * r["latency_s"] / max(r["duration_s"], 1e-9) for r in long)
    cpu_4s = sorted(4.0 * r["cpu_s"] / max(r["duration_s"], 1e-9) for r in long)
    return {"total": n, "wer": round(sum(r["wer"] for r in rows) / n, 4),
            "accuracy": round(sum(r["correct"] for r in rows) / n, 4),
            "wrong_flown": sum(r["wrong_flown"] for r in rows),
            "latency_s_mean": round(sum(r["latency_s"] for r in rows) / n, 4),
            "latency_4s_utterance_s": round(latency_4s[len(latency_4s) // 2], 4),
            "cpu_4s_utterance_s": round(cpu_4s[len(cpu_4s) // 2], 4)}


def format_table(report: dict[str, Any], failures: bool = False) -> str:
    """One line per voice/speed/noise group, the overall and held-out lines, failures."""
    head = (f"{'voice':<20}{'wpm':>5}{'noise':>8}{'WER %':>8}{'acc %':>8}{'wrong':>7}"
            f"{'lat s':>7}{'4 s utt':>9}{'cpu 4 s':>9}")
    lines = [head, "-" * len(head)]

    def line(name: str, wpm: str, noise: str, s: dict[str, Any]) -> str:
        return (f"{name:<20}{wpm:>5}{noise:>8}{100 * s['wer']:>8.1f}{100 * s['accuracy']:>8.1f}"
                f"{s['wrong_flown']:>7}{s['latency_s_mean']:>7.2f}"
                f"{s['latency_4s_utterance_s']:>9.2f}{s['cpu_4s_utterance_s']:>9.2f}")

    for r in report["results"]:
        noise = "clean" if r["snr_db"] is None else f"{r['snr_db']:g} dB"
        mark = "" if r["held_out"] else " +" if f"{r['voice']}@{r['wpm']}" in SEEN else " *"
        lines.append(line(r["voice"] + mark, str(r["wpm"]), noise, r))
    lines.append("-" * len(head))
    lines.append(line("overall", "", "", report["overall"]))
    if report["held_out"]:
        lines.append(line("held out", "", "", report["held_out"]))
    if report.get("held_out_paper"):
        lines.append(line("held out, paper", "", "", report["held_out_paper"]))
    lines.append("* tuned on, + looked at; wrong: flown with other goals than typed; "
                 "4 s utt / cpu 4 s: median wall / CPU time of utterances >= 2 s, scaled to 4 s")
    if failures:
        lines += [f"  {r['voice']}@{r['wpm']} {r['snr_db']}: {r['spoken']!r} -> "
                  f"{r['transcript']!r} ({r['confidence']:.2f})"
                  for r in report["rows"] if not r["correct"]]
    return "\n".join(lines)


def run_voice_bench(voices: Sequence[tuple[str, int]], noise: Sequence[float | None],
                    config: Config, held_out: Sequence[str] = HELD_OUT,
                    report: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Every command in every voice, speed and noise level; see `summarise`."""
    cached_transcriber(config)  # build (and fail) before the first case
    rows = []
    for voice, wpm in voices:
        for snr in noise:
            rows += [{"category": category, **run_one(typed, n, voice, wpm, snr, config)}
                     for category, typed, n in COMMANDS]
            if report:
                report(f"bench voice: {voice}@{wpm} {snr or 'clean'} done")
    return summarise(rows, held_out)


def _noise(text: str) -> list[float | None]:
    try:
        return [None if p.strip() == "clean" else float(p) for p in text.split(",")]
    except ValueError:
        raise InvalidInput(f"--noise wants clean or SNR dB values, got {text!r}") from None


def main(argv: Sequence[str] | None = None, prog: str = "bench_voice") -> int:
    """Run the benchmark from the command line; progress lines go to stderr."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("--voices", default=",".join((*TUNED, *SEEN, *HELD_OUT)),
                        help="espeak-ng VOICE@WPM list (default: tuned, looked-at and "
                        "held-out voices)")
    parser.add_argument("--noise", default="clean,20", help="clean and/or SNR values, dB")
    add_transcriber_options(parser)
    parser.add_argument("--repair", action=argparse.BooleanOptionalAction, default=None,
                        help="whisper, n-best > 1: repair refused transcripts by sound "
                        "(default: [voice] repair)")
    parser.add_argument("--ambiguity-weight", type=float, help="whisper, n-best > 1: how "
                        "much the beam's weight on other plans lowers confidence (0: off; "
                        "default: [voice] ambiguity_weight)")
    parser.add_argument("--failures", action="store_true", help="list each failing case")
    add_json_option(parser)
    args = parser.parse_args(argv)
    config = voice_config(Config(), args)
    report = run_voice_bench(parse_voices(args.voices), _noise(args.noise), config,
                             report=progress)
    written = emit_report(report, format_table(report, args.failures), args.json)
    if written:
        print(f"wrote {written}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
