"""Print deb-src entries (deb822) for the Debian archives this machine already installs from.

Read from /etc/apt/sources.list.d/*.sources (deb822) and /etc/apt/sources.list (one-line
format): every enabled 'deb' entry of Debian's own archive becomes a 'deb-src' entry with the
same URIs, suites, components and Signed-By. Debian's own: a Debian release's suite, and signed
by Debian's archive keyring (or by the keys apt trusts, where the entry names none); an entry
pinned to another key is another archive, left out, as is a key given inline. Nothing is
invented: no entry, exit 1. Run by scripts/mobile_compilers.sh with Debian's /usr/bin/python3.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

APT = Path("/etc/apt")
RELEASE = re.compile(r"^(bookworm|trixie|bullseye|forky|sid|stable|testing|unstable)(-updates|-security)?$")
DEBIAN_KEYRING = "/usr/share/keyrings/debian-archive-keyring.gpg"


def deb822_entries(text: str) -> list[dict[str, str]]:
    """The stanzas whose Types include deb and that are not disabled; field names as deb822
    has them, case-insensitive; a value continued on further lines is kept whole (an inline key)."""
    entries = []
    for stanza in re.split(r"\n[ \t]*\n", text):
        fields: dict[str, str] = {}
        last = None
        for line in stanza.splitlines():
            if line.lstrip().startswith("#"):
                continue
            if line[:1] in (" ", "\t") and last is not None:
                fields[last] += "\n" + line
                continue
            if ":" not in line:
                continue
            name, _, value = line.partition(":")
            last = name.strip().lower()
            fields[last] = value.strip()
        if "deb" in fields.get("types", "").split() and fields.get("enabled", "yes").strip().lower() != "no":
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
                if option.lower().startswith("signed-by="):
                    signed_by = option.split("=", 1)[1]
        elif line.startswith("deb "):
            rest = line[4:]
        else:
            continue
        words = rest.split()
        if len(words) >= 3:
            entry = {"uris": words[0], "suites": words[1], "components": " ".join(words[2:])}
            if signed_by:
                entry["signed-by"] = signed_by
            entries.append(entry)
    return entries


def is_debian(entry: dict[str, str]) -> bool:
    key = entry.get("signed-by", "")
    return key in ("", DEBIAN_KEYRING) and bool(entry.get("uris"))


def main(apt: Path = APT) -> int:
    found: list[dict[str, str]] = []
    for path in sorted((apt / "sources.list.d").glob("*.sources")):
        found += deb822_entries(path.read_text(encoding="utf-8", errors="replace"))
    listing = apt / "sources.list"
    if listing.is_file():
        found += one_line_entries(listing.read_text(encoding="utf-8", errors="replace"))
    stanzas = []
    for entry in found:
        suites = [suite for suite in entry.get("suites", "").split() if RELEASE.match(suite)]
        if not suites or not is_debian(entry):
            continue
        lines = ["Types: deb-src", f"URIs: {entry['uris']}", f"Suites: {' '.join(suites)}"]
        lines.append(f"Components: {entry.get('components', 'main')}")
        if entry.get("signed-by"):
            lines.append(f"Signed-By: {entry['signed-by']}")
        stanzas.append("\n".join(lines))
    if not stanzas:
        return 1
    print("\n\n".join(stanzas))
    return 0


if __name__ == "__main__":
    sys.exit(main())
