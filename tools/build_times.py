#!/usr/bin/env python3
"""The report of a timed build (tools/build-times.sh): the files by CPU seconds, the totals and
the critical path, from the log of tools/time-compile.sh and CMake's target graph."""
import argparse
import collections
import os
import re
import sys


def read_log(path):
    """Each compile or link: (start, end, cpu, wall, file shown, target)."""
    build = os.path.dirname(os.path.abspath(path))
    steps = []
    with open(path) as f:
        for line in f:
            parts = line.split(None, 5)
            if len(parts) < 6:
                continue
            start, end, cpu, wall = map(float, parts[:4])
            folder, out = parts[4], parts[5].strip()
            rel = os.path.relpath(folder, build)
            avr = rel == "avr" or rel.startswith("avr" + os.sep)
            m = re.match(r"(?:.*/)?CMakeFiles/([^/]+)\.dir/(.*)\.o(?:bj)?$", out)
            if m:
                target, source = m.group(1), m.group(2)
                shown = os.path.normpath(os.path.join(rel, source))
                if source.startswith("Unity/"):  # a batch of the target's files
                    shown = "%s: %s" % (target, os.path.basename(source).replace("_cxx.cxx", ""))
            else:  # a link: its output is the target
                target = os.path.basename(out)
                shown = os.path.normpath(os.path.join(rel, out)) + " (link)"
            if avr:
                target = "firmware_avr"
            steps.append((start, end, cpu, wall, shown, target))
    return steps


def read_graph(path):
    """target -> the targets it depends on, from cmake --graphviz."""
    names, deps = {}, collections.defaultdict(set)
    if not path or not os.path.exists(path):
        return deps
    text = open(path).read()
    for node, label in re.findall(r'"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"', text):
        names[node] = label
    for a, b in re.findall(r'"(node\d+)"\s*->\s*"(node\d+)"', text):
        deps[names[a]].add(names[b])
    return deps


def critical_path(steps, deps, root=None):
    """The longest chain with unlimited cores, as make schedules a tree: a target's files start
    once the targets it depends on are built, then its link. (finish s, [(target, s, file)])."""
    longest = collections.defaultdict(lambda: (0.0, ""))
    link = collections.defaultdict(float)
    for start, end, cpu, wall, shown, target in steps:
        if shown.endswith("(link)"):
            link[target] += wall
        elif target == "firmware_avr":  # a sub-build: its own make, taken as one step
            continue
        elif wall > longest[target][0]:
            longest[target] = (wall, shown)
    avr = [s for s in steps if s[5] == "firmware_avr"]
    avr_span = (max(s[1] for s in avr) - min(s[0] for s in avr)) if avr else 0.0
    memo = {}

    def finish(t, seen=()):
        if t in memo:
            return memo[t]
        if t in seen:
            return (0.0, [])
        before = (0.0, [])
        for d in deps.get(t, ()):
            f = finish(d, seen + (t,))
            if f[0] > before[0]:
                before = f
        own = avr_span if t == "firmware_avr" else longest[t][0] + link[t]
        what = "the AVR sub-build" if t == "firmware_avr" else longest[t][1]
        chain = before[1] + ([(t, own, what)] if own > 0 else [])
        memo[t] = (before[0] + own, chain)
        return memo[t]

    targets = {s[5] for s in steps} | set(deps)
    if root:
        return finish(root)
    return max((finish(t) for t in targets), key=lambda f: f[0], default=(0.0, []))


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("log")
    p.add_argument("--graph")
    p.add_argument("--top", type=int, default=15)
    p.add_argument("--target", help="the target built (default: the whole tree)")
    p.add_argument("--configure", type=float, help="configure wall seconds")
    p.add_argument("--wall", type=float, help="build wall seconds")
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args()
    steps = read_log(a.log)
    if not steps:
        sys.exit("build_times: no compile in " + a.log)
    deps = read_graph(a.graph)
    compiles = [s for s in steps if not s[4].endswith("(link)")]
    links = [s for s in steps if s[4].endswith("(link)")]
    cpu = sum(s[2] for s in steps)
    avr = sum(s[2] for s in steps if s[5] == "firmware_avr")
    span = max(s[1] for s in steps) - min(s[0] for s in steps)
    print("built: %s" % (a.target or "the whole tree"))
    if a.wall is not None:
        line = "wall: build %.1f s" % a.wall
        if a.configure is not None:
            line += ", configure %.1f s before it" % a.configure
        print(line)
    print("CPU: %.1f s in %d compiles and %d links (of which the AVR sub-build %.1f s); "
          "the steps span %.1f s, %.0f %% of %d cores busy"
          % (cpu, len(compiles), len(links), avr, span, 100 * cpu / (span * a.jobs), a.jobs))
    total, chain = critical_path(steps, deps, a.target)
    print("critical path with unlimited cores (make's order: a target after its dependencies, "
          "then its slowest file and its link): %.1f s" % total)
    for target, own, what in chain:
        print("  %6.1f s  %-18s %s" % (own, target, what))
    print("by target, CPU s:")
    per = collections.Counter()
    for s in steps:
        per[s[5]] += s[2]
    for target, c in per.most_common(12):
        print("  %6.1f  %s" % (c, target))
    print("the %d slowest files, CPU s (wall s):" % a.top)
    for s in sorted(compiles, key=lambda s: -s[2])[: a.top]:
        print("  %6.1f (%5.1f)  %s" % (s[2], s[3], s[4]))


if __name__ == "__main__":
    main()
