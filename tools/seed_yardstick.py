#!/usr/bin/python3
"""The seed yardstick for a map written before tools/accuracy_map.py had one: from its
accuracy.json, the seed scatter (sample s.d. of the seed rows' means) and each setting's
deviation divided by sqrt 2 times it (the scatter of a difference of two independent runs),
as accuracy_map.py's "/ seeds" columns. Prints a Markdown table.

    /usr/bin/python3 tools/seed_yardstick.py docs/images/MAP/accuracy.json

Needs Debian's python3-numpy and a map with at least three seed rows. A setting run at several
seeds is marked "paired": its deviation's yardstick is the standard error of its paired
differences, which the map shows."""
import json
import math
import sys

import numpy as np

OBSERVABLES = ("mu", "phi", "L", "chi")


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    result = json.load(open(argv[1]))
    if "seed_scatter" in result:
        sys.exit(f"seed_yardstick: {argv[1]} has its '/ seeds' columns already (accuracy.md beside it)")
    seeds = result.get("seed", [])
    if len(seeds) < 3:
        sys.exit(f"seed_yardstick: {argv[1]} has {len(seeds)} seed rows; three are needed")
    scatter = {o: float(np.std([e[o]["mean"] for e in seeds], ddof=1)) for o in OBSERVABLES}
    print(f"Seed scatter ({len(seeds)} seeds): " +
          ", ".join(f"{o} {scatter[o]:.3g}" for o in OBSERVABLES) + ".")
    print()
    print("| knob | setting | d mu / seeds | d phi / seeds | d L / seeds |")
    print("|---|---|---|---|---|")
    for knob, entries in result.items():
        if knob == "seed":
            continue
        for e in entries:
            if e["reference"]:
                continue
            if len(e.get("seeds", [])) > 1:  # a paired mean: its own standard error is the yardstick
                print(f"| {knob} | {e['setting']} (seeds {e['seeds']}) | paired | paired | paired |")
                continue

            def ratio(o):
                d, s = e[o]["deviation"], math.sqrt(2) * scatter[o]
                return f"{d / s:+.1f}" if d is not None and s > 0 else "-"

            print(f"| {knob} | {e['setting']} | {ratio('mu')} | {ratio('phi')} | {ratio('L')} |")


if __name__ == "__main__":
    main(sys.argv)
