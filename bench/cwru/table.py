#!/usr/bin/env python3
"""The CWRU benchmark as a Markdown table, from `ballpass diagnose --measured DIR --json` arrays.

    ballpass diagnose --measured DE12/ --fs 12000 --json > de12.json
    python3 bench/cwru/table.py "12 kHz drive end" de12.json > table.md

Each argument pair is a title and a JSON file; the output has, per set, one row a record
(label from the file name, verdict, confidence, the band and how it was found, its kurtosis, the
three scores, the speed used where it was read from the signal) and the counts per class.
Standard library only.
"""

import json
import sys

CLASSES = ["none", "inner", "outer", "ball"]


def route(r):
    b = r["band"]
    how = {"kurtogram": f"kurtogram {b['level']:g}", "whitened": "pre-whitened", "given": "given"}
    return f"{b['lo_hz']:.0f}–{b['hi_hz']:.0f} Hz ({how.get(r.get('route', 'kurtogram'), '?')})"


def table(title, records):
    out = [f"### {title}", ""]
    out.append("| record | label | verdict | confidence (dB) | band | kurtosis | inner / outer / ball (dB) | speed (rpm) |")
    out.append("|---|---|---|---|---|---|---|---|")
    counts = {c: [0, 0] for c in CLASSES}
    wrong = 0
    for r in records:
        name = r["file"].replace("\\", "/").split("/")[-1]
        if "error" in r:
            out.append(f"| {name} | {r.get('label') or '—'} | error | | | | | |")
            continue
        lab, v = r.get("label"), r["verdict"]
        if lab in counts:
            counts[lab][1] += 1
            counts[lab][0] += v == lab
            wrong += v != lab and v != "none"
        verdict = v + "".join(f" or {a}" for a in r.get("ambiguous_with", []))
        if v != "none" and lab and v != lab:
            verdict = f"**{verdict}** (wrong)"
        conf = f"{r['confidence_db']:.1f}" if v != "none" else ""
        s = r["scores"]
        sp = r.get("speed", {})
        speed = f"{r['rpm']:.0f}"
        if sp.get("used"):
            speed = f"{sp['from_signal_rpm']:.0f} (file: {sp['given_rpm']:.0f})"
        out.append(
            f"| {name} | {lab or '—'} | {verdict} | {conf} | {route(r)} | {r['band']['kurtosis']:.2f} "
            f"| {s['inner']:.1f} / {s['outer']:.1f} / {s['ball']:.1f} | {speed} |"
        )
    out.append("")
    named = ", ".join(f"{c} {counts[c][0]} of {counts[c][1]}" for c in CLASSES if counts[c][1])
    out.append(f"Named right: {named}; wrong labels: {wrong}.")
    out.append("")
    return "\n".join(out)


def main(argv):
    if len(argv) < 2 or len(argv) % 2:
        sys.exit(__doc__)
    for title, path in zip(argv[::2], argv[1::2]):
        with open(path, encoding="utf-8") as f:
            print(table(title, json.load(f)))


if __name__ == "__main__":
    main(sys.argv[1:])
