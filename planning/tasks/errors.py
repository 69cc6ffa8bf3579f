"""The typed error of task planning."""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
from typing import Any, Optional

_ZH = Path(__file__).with_name("data") / "reasons_zh.json"


class PlanningError(Exception):
    """A Command that cannot be planned. ``reason`` is a stable code, ``detail`` the sentence in
    English, ``zh`` the operator's sentence in Chinese when there is one (``text`` has both),
    ``source`` the index of the Command action at fault (None: the whole Command)."""

    def __init__(self, reason: str, detail: str, source: Optional[int] = None, zh: Optional[str] = None):
        self.reason = reason
        self.detail = detail
        self.source = source
        self.zh = zh
        super().__init__(detail)

    @property
    def text(self) -> str:
        """What the console shows: the Chinese sentence, then the English one."""
        return f"{self.zh}。{self.detail}" if self.zh else self.detail

    def to_json(self) -> dict[str, Any]:
        return {"error": "PlanningError", "reason": self.reason, "detail": self.detail, "zh": self.zh,
                "source": self.source}


@lru_cache(maxsize=1)
def _zh() -> dict[str, Any]:
    return json.loads(_ZH.read_text(encoding="utf-8"))


def zh_word(code: Any) -> str:
    """A code (a verb, a side, a slot, a limb, a tool) in Chinese words; anything else as it is."""
    return _zh()["words"].get(str(code), str(code))


def zh_reason(reason: str, args: list[Any]) -> Optional[str]:
    """The Chinese sentence of a reason of reasons.json with its arguments, None if it has none."""
    template = _zh()["reasons"].get(reason)
    return template.format(*[zh_word(a) for a in args]) if template else None


def zh_step(verb: str, index: int) -> str:
    """第2步（剪断）: the Command action at fault, as the operator counts them."""
    return f"第{index + 1}步（{zh_word(verb)}）"
