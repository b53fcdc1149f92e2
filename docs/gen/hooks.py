"""MkDocs hook: fill the result placeholders of the pages from ``docs/generated/numbers.json``.

A page writes a number that the code computes as ``{{ section.key }}`` (double braces); this hook replaces it
with the text ``python docs/gen/generate.py`` recorded. An unknown key fails the build (strict or not).
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from mkdocs.exceptions import PluginError

NUMBERS = Path(__file__).resolve().parents[1] / "generated" / "numbers.json"
#: A placeholder: two braces, a dotted key, two braces.
PLACEHOLDER = re.compile(r"\{\{\s*([A-Za-z0-9_.-]+)\s*\}\}")


def on_page_markdown(markdown: str, page: Any, **kwargs: Any) -> str:
    numbers = json.loads(NUMBERS.read_text())

    def fill(m: re.Match[str]) -> str:
        entry = numbers.get(m.group(1))
        if entry is None:
            raise PluginError(f"{page.file.src_uri}: {{{{ {m.group(1)} }}}} is not in docs/generated/numbers.json: "
                              "run python docs/gen/generate.py")
        return str(entry["text"])

    return PLACEHOLDER.sub(fill, markdown)
