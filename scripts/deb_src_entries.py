"""Print deb-src entries (deb822) for the Debian archives this machine already installs from.

Read from /etc/apt/sources.list.d/*.sources (deb822) and /etc/apt/sources.list (one-line
format): every 'deb' entry whose suite is a Debian release's becomes a 'deb-src' entry with the
same URIs, suites, components and Signed-By key. Nothing is invented: no entry, exit 1.
Run by scripts/mobile_compilers.sh with Debian's /usr/bin/python3 (no packages needed).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

APT = Path("/etc/apt")
RELEASE = re.compile(r"^(bookworm|trixie|bullseye|sid|stable|testing|unstable)(-updates|-security)?$")


def deb822_entries(text: str) -> list[dict[str, str]]:
    entries = []
    for stanza in re.split(r"\n[ \t]*\n", text):
        fields: dict[str, str] = {}
        for line in stanza.splitlines():
            if line.lstrip().startswith("#") or ":" not in line:
                continue
            name, _, value = line.partition(":")
            fields[name.strip()] = value.strip()
        if "deb" in fields.get("Types", "").split() and fields.get("Enabled", "yes") != "no":
            entries.append(fields)
    return entries


def one_line_entries(text: str) -> list[dict[str, str]]:
    entries = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        options = re.match(r"^deb\s+\[([^\]]*)\]\s+(.*)$", line)
        signed_by = ""
        if options:
            rest = options.group(2)
            for option in options.group(1).split():
                if option.startswith("signed-by="):
                    signed_by = option.split("=", 1)[1]
        elif line.startswith("deb "):
            rest = line[4:]
        else:
            continue
        words = rest.split()
        if len(words) >= 3:
            entry = {"URIs": words[0], "Suites": words[1], "Components": " ".join(words[2:])}
            if signed_by:
                entry["Signed-By"] = signed_by
            entries.append(entry)
    return entries


def main(apt: Path = APT) -> int:
    found: list[dict[str, str]] = []
    for path in sorted((apt / "sources.list.d").glob("*.sources")):
        found += deb822_entries(path.read_text(encoding="utf-8", errors="replace"))
    listing = apt / "sources.list"
    if listing.is_file():
        found += one_line_entries(listing.read_text(encoding="utf-8", errors="replace"))
    stanzas = []
    for entry in found:
        suites = [suite for suite in entry.get("Suites", "").split() if RELEASE.match(suite)]
        if not suites or not entry.get("URIs"):
            continue
        lines = ["Types: deb-src", f"URIs: {entry['URIs']}", f"Suites: {' '.join(suites)}"]
        lines.append(f"Components: {entry.get('Components', 'main')}")
        if entry.get("Signed-By"):
            lines.append(f"Signed-By: {entry['Signed-By']}")
        stanzas.append("\n".join(lines))
    if not stanzas:
        return 1
    print("\n\n".join(stanzas))
    return 0


if __name__ == "__main__":
    sys.exit(main())
