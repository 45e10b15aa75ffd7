"""The ``[llm]`` config section: settings of the LLM planners (gemini, openai, local).

A module of `skysim.config`, so the core config stays small; ``Config.llm`` holds one.
No SDK is imported here. API keys are never configuration: they come from the
environment only (``GEMINI_API_KEY``, ``OPENAI_API_KEY``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from skysim.errors import ConfigError

LLM_MODES = ("coordinates", "program")
"""coordinates: the paper's answer, a Python list of N [x, y, z]; program: a JSON
formation program compiled by ``skysim.formations`` (length independent of N)."""


@dataclass(frozen=True)
class LlmParams:
    """How the LLM planners call their model.

    model: model name (gemini/openai) or GGUF path or shipped name (local: "smollm2",
        "gemma3"); "" = the backend's default.
    base_url: API endpoint (openai: any OpenAI-compatible server; gemini: a proxy);
        "" = the provider's default.
    """

    model: str = ""
    base_url: str = ""
    timeout_s: float = 30.0
    """Per-request time limit, s (the whole plan is still bounded by planner.timeout_s)."""
    mode: str = "program"
    """Answer format: "program" (ours, flat in N) or "coordinates" (the paper's)."""
    retries: int = 2
    """Times a malformed or invalid answer is sent back with the error for correction."""
    temperature: float = 0.0
    max_tokens: int = 0
    """Answer token limit; 0 = sized to the mode and N."""
    chat_format: str = ""
    """local only: llama.cpp chat format ("" = from the GGUF; Gemma 3 needs "gemma")."""
    threads: int = 0
    """local only: CPU threads (0 = all cores)."""
    context_tokens: int = 0
    """local only: context window (0 = sized to the prompt, up to the model's limit)."""

    def validate(self) -> None:
        if self.mode not in LLM_MODES:
            raise ConfigError(f"llm.mode must be one of {', '.join(LLM_MODES)}, got "
                              f"{self.mode!r}")
        if not (math.isfinite(self.timeout_s) and self.timeout_s > 0):
            raise ConfigError(f"llm.timeout_s must be > 0, got {self.timeout_s!r}")
        if not (math.isfinite(self.temperature) and 0.0 <= self.temperature <= 2.0):
            raise ConfigError(f"llm.temperature must lie in [0, 2], got {self.temperature!r}")
        for name in ("retries", "max_tokens", "threads", "context_tokens"):
            value = getattr(self, name)
            if value < 0 or (name == "retries" and value > 10):
                raise ConfigError(f"llm.{name} must be >= 0"
                                  f"{' and <= 10' if name == 'retries' else ''}, got {value!r}")
