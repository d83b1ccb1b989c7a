#!/usr/bin/env python3
"""Board constants written as literals in host/ (issue 26): each one comes from
firmware/core/board.hpp (Ts, the ADC's steps and full scale, the PWM's top, the supply, the baud
rate). Comments and string literals are not code and are skipped; what is left is matched
against the patterns below. Exit 1 with one line per literal found, naming the constant to use.

usage: check_board_literals.py ROOT [DIR...]   (DIR defaults to host)
"""
import pathlib
import re
import sys

# (pattern, the board.hpp constant to use instead)
PATTERNS = [
    (re.compile(r"(?<![\w.])1023(?:\.0*)?(?![\w.])"), "board::kAdcMaxCounts"),
    (re.compile(r"(?<![\w.])1024(?:\.0*)?(?![\w.])"), "board::kAdcSteps / kEepromBytes"),
    (re.compile(r"(?<![\w.])255(?:\.0*)?(?![\w.])"), "board::kPwmMaxCounts"),
    (re.compile(r"(?<![\w.])256(?:\.0*)?(?![\w.])"), "board::kPwmMaxCounts + 1"),
    (re.compile(r"(?<![\w.])5\.0*(?![\w.])"), "board::kSupplyVolts"),
    (re.compile(r"(?<![\w.])9600(?![\w.])"), "board::kUartBaud"),
    (re.compile(r"(?<![\w.])100000\.0*(?![\w.])"), "board::kSamplePeriodUs"),
    # Ts: as a default, a divisor, a factor or a difference (0.1 as a fraction is not matched).
    (re.compile(r"\bts\s*=\s*0\.1(?![\w.])|[-/*]\s*0\.1(?![\w.])(?!\s*\*)"),
     "board::kSamplePeriodS"),
]

# Literals that are not the board's: (path, text on the line). Keep this short.
ALLOW = [
    ("host/board/serial_port.cpp", "B9600"),        # the termios speed table lists every rate
    ("host/hil/simavr_board.cpp", "stores_[256]"),  # the AVR's 256-byte I/O register space
]
# A char buffer's size is not a board constant.
BUFFER = re.compile(r"\bchar\s+\w+\[\s*\d+\s*\]")


def code_only(text):
    """The text with comments and string/char literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            k = text.find("(", i)
            delim = ")" + text[i + 2:k] + '"'
            j = text.find(delim, k)
            j = n if j < 0 else j + len(delim)
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # a digit separator 1'000
                out.append(c)
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def main(argv):
    root = pathlib.Path(argv[1])
    dirs = argv[2:] or ["host"]
    found = 0
    for d in dirs:
        for f in sorted((root / d).rglob("*")):
            if f.suffix not in (".cpp", ".hpp", ".h"):
                continue
            rel = f.relative_to(root).as_posix()
            for no, line in enumerate(code_only(f.read_text()).split("\n"), 1):
                line = BUFFER.sub("", line)
                if any(rel == p and t in line for p, t in ALLOW):
                    continue
                for pattern, constant in PATTERNS:
                    m = pattern.search(line)
                    if m:
                        print(f"{rel}:{no}: board literal '{m.group(0).strip()}': use {constant} "
                              f"(firmware/core/board.hpp)")
                        found += 1
    if found:
        print(f"{found} board literal(s) outside firmware/core/board.hpp")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
