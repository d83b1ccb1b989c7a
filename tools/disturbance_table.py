#!/usr/bin/env python3
"""The README's disturbance table: each controller at a constant 2.5 V reference (`ref 2.5` sent
at t = 0), a load across C2 or an input offset applied at 20 s, in simavr (the real .hex,
`lazo hil`) and host-native (`lazo sim`); 30 s recorded after it.

usage: tools/disturbance_table.py [LAZO]   (default build/host/cli/lazo)

Columns: the largest deviation from r after the disturbance; the time from the disturbance to
the first sample after which every sample is within 2 % of r (0 when it never left the band,
"not back" when the last sample is outside), both up to the fault when one latched; r - y 30 s
after it; the fault the firmware latched, if any (its #fault line: it then drives u to 0).
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

T = 20.0
AFTER = 30.0
REF = 2.5
CASES = [("100 kOhm load", ["--load", "100k@20"]), ("47 kOhm load", ["--load", "47k@20"]),
         ("+0.2 V input offset", ["--input-offset", "0.2@20"]),
         ("-0.2 V input offset", ["--input-offset", "-0.2@20"])]
CONTROLLERS = ["pi", "state-feedback"]


def run(lazo, command, controller, extra, folder):
    csv_path = os.path.join(folder, "run.csv")
    args = [lazo, command, "--no-plot", "--json", "--duration", str(T + AFTER + 0.1), "--send",
            "0:ref 2.5\\n", "--controller", controller, "--csv", csv_path, "--lines",
            os.path.join(folder, "run.txt")] + extra
    if command == "hil":
        args.append("--no-compare")
    report = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    with open(csv_path) as f:
        rows = [(float(r["t"]), float(r["y"])) for r in csv.DictReader(f)]
    faults = [l for l in report["board_lines"] if l.startswith("#fault") and "f=none" not in l]
    return rows, faults


def fault_time(faults):
    # "#fault f=stuck n=283": the sample count when it latched.
    return int(faults[0].split("n=")[1].split()[0]) * 0.1 if faults else None


def measure(rows, faults):
    tf = fault_time(faults)
    # Up to the fault, if one latched: after it u is 0 and y falls to 0.
    after = [(t, y) for t, y in rows if t >= T and (tf is None or t < tf)]
    outside = [t for t, y in after if abs(y - REF) > 0.02 * REF]
    worst = max(abs(y - REF) for _, y in after)
    if not outside:
        back = "0 (stayed in)"
    elif outside[-1] >= after[-1][0]:
        back = "not back"
    else:
        back = "%.1f s" % (outside[-1] + 0.1 - T)
    error = REF - min(rows, key=lambda p: abs(p[0] - (T + AFTER)))[1]
    fault = "%s at %.1f s" % (faults[0].split("f=")[1].split()[0], tf) if faults else "none"
    return "%.0f mV" % (1000 * worst), back, "%+.0f mV" % (1000 * error), fault


def main():
    lazo = sys.argv[1] if len(sys.argv) > 1 else "build/host/cli/lazo"
    print("| controller | disturbance at 20 s | run | largest deviation | back in the 2 % band "
          "| r - y 30 s after | fault latched |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for controller in CONTROLLERS:
            for name, extra in CASES:
                for command, label in (("hil", "simavr"), ("sim", "host-native")):
                    cells = measure(*run(lazo, command, controller, extra, folder))
                    print("| %s | %s | %s | %s |" % (controller, name, label, " | ".join(cells)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
